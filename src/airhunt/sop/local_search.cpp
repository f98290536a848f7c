#include "airhunt/sop/local_search.hpp"

#include <algorithm>

namespace airhunt::sop {
namespace {
// Moves must gain more than this (relative to the path cost) to count, so rounding noise of
// double costs cannot make the search cycle.
constexpr double kRelativeEpsilon = 1e-12;
}  // namespace

Sop3Exchange::Sop3Exchange(const SopProblem& problem, bool reversals, int max_segment, bool gain_filter)
    : problem_(problem), reversals_(reversals), gain_filter_(gain_filter), max_segment_(max_segment > 0 ? max_segment : problem.size()), n_(problem.size()), costs_(problem.costs().data()) {
  AIRHUNT_CHECK(problem.IsFeasible());
  mark_.assign(n_, 0);
  queued_.assign(n_, 0);
  position_.assign(n_, 0);
}

void Sop3Exchange::SetOrder(const std::vector<int>& order) {
  AIRHUNT_CHECK(CheckOrder(problem_, order).ok());
  order_ = order;
  for (int p = 0; p < n_; ++p) position_[order_[p]] = p;
  cost_ = OrderCost(problem_, order_);
  queue_.clear();
  queue_head_ = 0;
  std::fill(queued_.begin(), queued_.end(), 0);
  for (int p = 0; p < n_; ++p) Push(p);
}

void Sop3Exchange::Restore(const std::vector<int>& order, double cost) {
  order_ = order;
  for (int p = 0; p < n_; ++p) position_[order_[p]] = p;
  cost_ = cost;
  for (std::size_t q = queue_head_; q < queue_.size(); ++q) queued_[queue_[q]] = 0;
  queue_.clear();
  queue_head_ = 0;
}

double Sop3Exchange::RecomputeCost() {
  cost_ = OrderCost(problem_, order_);
  return cost_;
}

void Sop3Exchange::Push(int position) {
  if (position < 0 || position >= n_) return;
  const int v = order_[position];
  if (queued_[v]) return;
  queued_[v] = 1;
  queue_.push_back(v);
}

void Sop3Exchange::ApplySwap(int i, int j, int k) {
  const double delta = c(order_[i - 1], order_[j + 1]) + c(order_[k], order_[i]) + c(order_[j], order_[k + 1]) -
                       c(order_[i - 1], order_[i]) - c(order_[j], order_[j + 1]) - c(order_[k], order_[k + 1]);
  std::rotate(order_.begin() + i, order_.begin() + j + 1, order_.begin() + k + 1);
  for (int p = i; p <= k; ++p) position_[order_[p]] = p;
  cost_ += delta;
  const int r_len = k - j;
  for (int p : {i - 2, i - 1, i, i + r_len - 1, i + r_len, k, k + 1}) Push(p);
}

void Sop3Exchange::ApplyReversal(int i, int k, double delta) {
  std::reverse(order_.begin() + i, order_.begin() + k + 1);
  for (int p = i; p <= k; ++p) position_[order_[p]] = p;
  cost_ += delta;
  for (int p : {i - 2, i - 1, i, k - 1, k, k + 1}) Push(p);
}

// Anchor h: reverse o[h+1..k]. Removed arcs (o[h], o[h+1]) and (o[k], o[k+1]); the inner arcs
// change direction (forward and reverse sums grow with k).
bool Sop3Exchange::SearchReversal(int h) {
  const int i = h + 1;
  if (i > n_ - 3) return false;
  const int* o = order_.data();
  const int a = o[h];
  const int first = o[i];
  const double eps = kRelativeEpsilon * (1.0 + cost_);
  ++stamp_;
  for (int x : problem_.ImmediateSuccessors(first)) mark_[x] = stamp_;
  double forward = 0.0;
  double backward = 0.0;
  for (int k = i + 1; k <= n_ - 2; ++k) {
    const int y = o[k];
    if (mark_[y] == stamp_) break;  // y has a predecessor inside the segment
    forward += c(o[k - 1], y);
    backward += c(y, o[k - 1]);
    const int b = o[k + 1];
    const double delta = c(a, y) + c(first, b) - c(a, first) - c(y, b) + backward - forward;
    if (delta < -eps) {
      ApplyReversal(i, k, delta);
      return true;
    }
    for (int x : problem_.ImmediateSuccessors(y)) mark_[x] = stamp_;
  }
  return false;
}

// Anchor h: the removed arcs are (o[h], o[h+1]), (o[j], o[j+1]), (o[k], o[k+1]) with L = o[h+1..j].
bool Sop3Exchange::SearchForward(int h) {
  const int i = h + 1;
  if (i > n_ - 3) return false;
  const int* o = order_.data();
  const int a = o[h];
  const int first_l = o[i];
  const double c_a_first = c(a, first_l);
  const double eps = kRelativeEpsilon * (1.0 + cost_);
  ++stamp_;
  const int j_end = std::min(n_ - 3, i + max_segment_ - 1);
  for (int j = i; j <= j_end; ++j) {
    const int last_l = o[j];
    for (int x : problem_.ImmediateSuccessors(last_l)) mark_[x] = stamp_;
    const int first_r = o[j + 1];
    if (mark_[first_r] == stamp_) continue;
    const double gain_at_a = c_a_first - c(a, first_r);
    // Gain criterion (as in Lin-Kernighan): look only at moves whose new arc out of the anchor is
    // cheaper than the old one. Every improving move has a positive gain at its first or last
    // exchanged arc pair or in the middle one, so with the backward search (which applies the
    // same test at its anchor) only moves whose gain sits in the middle pair alone are skipped.
    if (gain_filter_ && gain_at_a <= 0.0) continue;
    const double part = c(a, first_r) - c_a_first - c(last_l, first_r);
    const int k_end = std::min(n_ - 2, j + max_segment_);
    for (int k = j + 1; k <= k_end; ++k) {
      const int y = o[k];
      if (mark_[y] == stamp_) break;
      const int b = o[k + 1];
      const double delta = part + c(y, first_l) + c(last_l, b) - c(y, b);
      if (delta < -eps) {
        ApplySwap(i, j, k);
        return true;
      }
    }
  }
  return false;
}

// Anchor e: the removed arcs are (o[k], o[e]) with k = e-1, R = o[j+1..k], L = o[i..j].
bool Sop3Exchange::SearchBackward(int e) {
  const int k = e - 1;
  if (k < 2) return false;
  const int* o = order_.data();
  const int b = o[e];
  const int last_r = o[k];
  const double c_last_b = c(last_r, b);
  const double eps = kRelativeEpsilon * (1.0 + cost_);
  ++stamp_;
  const int j_begin = std::max(1, k - max_segment_);
  for (int j = k - 1; j >= j_begin; --j) {
    const int first_r = o[j + 1];
    for (int x : problem_.ImmediatePredecessors(first_r)) mark_[x] = stamp_;
    const int last_l = o[j];
    if (mark_[last_l] == stamp_) continue;
    if (gain_filter_ && c_last_b - c(last_l, b) <= 0.0) continue;
    const double part = c(last_l, b) - c_last_b - c(last_l, first_r);
    const int i_begin = std::max(1, j - max_segment_ + 1);
    for (int i = j; i >= i_begin; --i) {
      const int x = o[i];
      if (mark_[x] == stamp_) break;
      const int a = o[i - 1];
      const double delta = part + c(a, first_r) + c(last_r, x) - c(a, x);
      if (delta < -eps) {
        ApplySwap(i, j, k);
        return true;
      }
    }
  }
  return false;
}

std::int64_t Sop3Exchange::Optimize(const Deadline& deadline) {
  std::int64_t moves = 0;
  std::int64_t searched = 0;
  while (queue_head_ < queue_.size()) {
    if ((++searched & 63) == 0 && deadline.Expired()) break;
    const int v = queue_[queue_head_++];
    queued_[v] = 0;
    const int p = position_[v];
    if (SearchForward(p) || SearchBackward(p) || (reversals_ && SearchReversal(p))) {
      ++moves;
      Push(position_[v]);
    }
    if (queue_head_ > 4096 && queue_head_ * 2 > queue_.size()) {
      queue_.erase(queue_.begin(), queue_.begin() + static_cast<std::ptrdiff_t>(queue_head_));
      queue_head_ = 0;
    }
  }
  if (queue_head_ >= queue_.size()) {
    queue_.clear();
    queue_head_ = 0;
  }
  return moves;
}

bool Sop3Exchange::RandomSwap(Rng& rng, int max_segment) {
  if (n_ < 4) return false;
  for (int attempt = 0; attempt < 20; ++attempt) {
    const int i = static_cast<int>(rng.UniformInt(1, n_ - 3));
    const int len_l = static_cast<int>(rng.UniformInt(1, std::max(1, max_segment)));
    const int j_max = std::min(n_ - 3, i + len_l - 1);
    ++stamp_;
    for (int j = i; j <= j_max; ++j) {
      for (int x : problem_.ImmediateSuccessors(order_[j])) mark_[x] = stamp_;
    }
    const int j = j_max;
    int k_max = j;
    while (k_max + 1 <= n_ - 2 && k_max - j < max_segment && mark_[order_[k_max + 1]] != stamp_) ++k_max;
    if (k_max == j) continue;
    const int k = static_cast<int>(rng.UniformInt(j + 1, k_max));
    ApplySwap(i, j, k);
    return true;
  }
  return false;
}

}  // namespace airhunt::sop
