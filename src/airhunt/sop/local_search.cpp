#include "airhunt/sop/local_search.hpp"

#include <algorithm>

namespace airhunt::sop {

Sop3Exchange::Sop3Exchange(const SopProblem& problem, bool reversals, int max_segment, bool gain_filter,
                           bool reversed_exchanges)
    : problem_(problem), reversals_(reversals), gain_filter_(gain_filter), reversed_exchanges_(reversed_exchanges), max_segment_(max_segment > 0 ? max_segment : problem.size()), n_(problem.size()), costs_(problem.costs().data()) {
  AIRHUNT_CHECK(problem.IsFeasible());
  mark_.assign(n_, 0);
  mark_r_.assign(n_, 0);
  queue_.Reset(n_);
  position_.assign(n_, 0);
}

void Sop3Exchange::SetOrder(const std::vector<int>& order) {
  AIRHUNT_CHECK(CheckOrder(problem_, order).ok());
  order_ = order;
  for (int p = 0; p < n_; ++p) position_[order_[p]] = p;
  cost_ = OrderCost(problem_, order_);
  queue_.Reset(n_);
  for (int p = 0; p < n_; ++p) Push(p);
}

void Sop3Exchange::Restore(const std::vector<int>& order, double cost) {
  order_ = order;
  for (int p = 0; p < n_; ++p) position_[order_[p]] = p;
  cost_ = cost;
  queue_.Clear();
}

double Sop3Exchange::RecomputeCost() {
  cost_ = OrderCost(problem_, order_);
  return cost_;
}

void Sop3Exchange::Push(int position) {
  if (position < 0 || position >= n_) return;
  queue_.Push(order_[position]);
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

double Sop3Exchange::ApplyExchange(int i, int j, int k, ExchangeKind kind) {
  const auto span_cost = [&](int from, int to) {
    double sum = 0.0;
    for (int p = from; p < to; ++p) sum += c(order_[p], order_[p + 1]);
    return sum;
  };
  const double before = span_cost(i - 1, k + 1);
  const auto first = order_.begin();
  const int r_len = k - j;
  if (kind == ExchangeKind::kReverseBoth) {
    std::reverse(first + i, first + j + 1);
    std::reverse(first + j + 1, first + k + 1);
  } else {
    std::rotate(first + i, first + j + 1, first + k + 1);  // R now at [i, i+r_len), L at [i+r_len, k]
    if (kind == ExchangeKind::kSwapReverseL) std::reverse(first + i + r_len, first + k + 1);
    if (kind == ExchangeKind::kSwapReverseR) std::reverse(first + i, first + i + r_len);
  }
  for (int p = i; p <= k; ++p) position_[order_[p]] = p;
  const double delta = span_cost(i - 1, k + 1) - before;
  cost_ += delta;
  const int mid = kind == ExchangeKind::kReverseBoth ? j + 1 : i + r_len;
  for (int p : {i - 2, i - 1, i, mid - 1, mid, k, k + 1}) Push(p);
  return delta;
}

void Sop3Exchange::NextStamp(std::vector<std::uint32_t>& marks, std::uint32_t& stamp) {
  if (++stamp == 0) {  // wrapped: old labels could alias the new stamp
    std::fill(marks.begin(), marks.end(), 0);
    stamp = 1;
  }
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
  const double eps = kRelativeMoveEpsilon * (1.0 + cost_);
  NextStamp(mark_, stamp_);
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
  const double eps = kRelativeMoveEpsilon * (1.0 + cost_);
  NextStamp(mark_, stamp_);
  const int j_end = std::min(n_ - 3, i + max_segment_ - 1);
  bool l_free = true;  // L has no precedence pair inside (so L' is feasible)
  double l_turn = 0.0;  // inner cost of L reversed minus inner cost of L
  for (int j = i; j <= j_end; ++j) {
    const int last_l = o[j];
    if (reversed_exchanges_) {
      if (mark_[last_l] == stamp_) l_free = false;
      if (j > i) l_turn += c(last_l, o[j - 1]) - c(o[j - 1], last_l);
    }
    for (int x : problem_.ImmediateSuccessors(last_l)) mark_[x] = stamp_;
    const int first_r = o[j + 1];
    if (mark_[first_r] == stamp_) continue;
    const double gain_at_a = c_a_first - c(a, first_r);
    // Gain criterion (as in Lin-Kernighan): look only at moves whose new arc out of the anchor is
    // cheaper than the old one. Every improving move has a positive gain at its first or last
    // exchanged arc pair or in the middle one, so with the backward search (which applies the
    // same test at its anchor) only moves whose gain sits in the middle pair alone are skipped.
    // The reversed reconnections get the same test on their own new arc out of the anchor.
    const bool swap_gain = !gain_filter_ || gain_at_a > 0.0;
    if (!swap_gain && !reversed_exchanges_) continue;
    const double part = c(a, first_r) - c_a_first - c(last_l, first_r);
    const int k_end = std::min(n_ - 2, j + max_segment_);
    if (!reversed_exchanges_) {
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
      continue;
    }
    const bool both_gain = !gain_filter_ || c(a, last_l) < c_a_first;
    NextStamp(mark_r_, stamp_r_);
    bool r_free = true;
    double r_turn = 0.0;
    const double removed_two = c_a_first + c(last_l, first_r);
    for (int k = j + 1; k <= k_end; ++k) {
      const int y = o[k];
      if (mark_[y] == stamp_) break;
      if (r_free) {
        if (mark_r_[y] == stamp_r_) {
          r_free = false;
        } else {
          for (int x : problem_.ImmediateSuccessors(y)) mark_r_[x] = stamp_r_;
        }
      }
      if (k > j + 1) r_turn += c(y, o[k - 1]) - c(o[k - 1], y);
      const int b = o[k + 1];
      const double c_y_b = c(y, b);
      const double removed = removed_two + c_y_b;
      if (swap_gain) {
        if (part + c(y, first_l) + c(last_l, b) - c_y_b < -eps) {
          ApplySwap(i, j, k);
          return true;
        }
        if (l_free && c(a, first_r) + c(y, last_l) + c(first_l, b) + l_turn - removed < -eps) {
          ApplyExchange(i, j, k, ExchangeKind::kSwapReverseL);
          return true;
        }
      }
      if (r_free) {
        if ((!gain_filter_ || c(a, y) < c_a_first) &&
            c(a, y) + c(first_r, first_l) + c(last_l, b) + r_turn - removed < -eps) {
          ApplyExchange(i, j, k, ExchangeKind::kSwapReverseR);
          return true;
        }
        if (l_free && both_gain &&
            c(a, last_l) + c(first_l, y) + c(first_r, b) + l_turn + r_turn - removed < -eps) {
          ApplyExchange(i, j, k, ExchangeKind::kReverseBoth);
          return true;
        }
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
  const double eps = kRelativeMoveEpsilon * (1.0 + cost_);
  NextStamp(mark_, stamp_);
  const int j_begin = std::max(1, k - max_segment_);
  bool r_free = true;
  double r_turn = 0.0;
  for (int j = k - 1; j >= j_begin; --j) {
    const int first_r = o[j + 1];
    if (reversed_exchanges_) {
      if (mark_[first_r] == stamp_) r_free = false;
      if (j + 1 < k) r_turn += c(o[j + 2], first_r) - c(first_r, o[j + 2]);
    }
    for (int x : problem_.ImmediatePredecessors(first_r)) mark_[x] = stamp_;
    const int last_l = o[j];
    if (mark_[last_l] == stamp_) continue;
    const bool swap_gain = !gain_filter_ || c_last_b - c(last_l, b) > 0.0;
    if (!swap_gain && !reversed_exchanges_) continue;
    const double part = c(last_l, b) - c_last_b - c(last_l, first_r);
    const int i_begin = std::max(1, j - max_segment_ + 1);
    if (!reversed_exchanges_) {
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
      continue;
    }
    const bool both_gain = !gain_filter_ || c(first_r, b) < c_last_b;
    NextStamp(mark_r_, stamp_r_);
    bool l_free = true;
    double l_turn = 0.0;
    const double removed_two = c_last_b + c(last_l, first_r);
    for (int i = j; i >= i_begin; --i) {
      const int x = o[i];
      if (mark_[x] == stamp_) break;
      if (l_free) {
        if (mark_r_[x] == stamp_r_) {
          l_free = false;
        } else {
          for (int q : problem_.ImmediatePredecessors(x)) mark_r_[q] = stamp_r_;
        }
      }
      if (i < j) l_turn += c(o[i + 1], x) - c(x, o[i + 1]);
      const int a = o[i - 1];
      const double c_a_x = c(a, x);
      const double removed = removed_two + c_a_x;
      if (swap_gain) {
        if (part + c(a, first_r) + c(last_r, x) - c_a_x < -eps) {
          ApplySwap(i, j, k);
          return true;
        }
        if (r_free && c(a, last_r) + c(first_r, x) + c(last_l, b) + r_turn - removed < -eps) {
          ApplyExchange(i, j, k, ExchangeKind::kSwapReverseR);
          return true;
        }
      }
      if (l_free) {
        // New arc into the anchor b: x -> b (R L') or first_r -> b (L' R').
        if ((!gain_filter_ || c(x, b) < c_last_b) &&
            c(a, first_r) + c(last_r, last_l) + c(x, b) + l_turn - removed < -eps) {
          ApplyExchange(i, j, k, ExchangeKind::kSwapReverseL);
          return true;
        }
        if (r_free && both_gain &&
            c(a, last_l) + c(x, last_r) + c(first_r, b) + l_turn + r_turn - removed < -eps) {
          ApplyExchange(i, j, k, ExchangeKind::kReverseBoth);
          return true;
        }
      }
    }
  }
  return false;
}

std::int64_t Sop3Exchange::Optimize(const Deadline& deadline) {
  std::int64_t moves = 0;
  std::int64_t searched = 0;
  while (!queue_.Empty()) {
    if ((++searched & 63) == 0 && deadline.Expired()) break;
    const int v = queue_.Pop();
    const int p = position_[v];
    if (SearchForward(p) || SearchBackward(p) || (reversals_ && SearchReversal(p))) {
      ++moves;
      Push(position_[v]);
    }
  }
  return moves;
}

bool Sop3Exchange::RandomSwap(Rng& rng, int max_segment) {
  if (n_ < 4) return false;
  for (int attempt = 0; attempt < 20; ++attempt) {
    const int i = static_cast<int>(rng.UniformInt(1, n_ - 3));
    const int len_l = static_cast<int>(rng.UniformInt(1, std::max(1, max_segment)));
    const int j_max = std::min(n_ - 3, i + len_l - 1);
    NextStamp(mark_, stamp_);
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
