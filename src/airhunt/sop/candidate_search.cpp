#include "airhunt/sop/candidate_search.hpp"

#include <algorithm>
#include <numeric>

namespace airhunt::sop {

CandidateSearch::CandidateSearch(const SopProblem& problem, int neighbours, int max_segment, bool segment_swaps)
    : problem_(problem),
      n_(problem.size()),
      max_segment_(std::max(1, max_segment)),
      segment_swaps_(segment_swaps),
      costs_(problem.costs().data()) {
  AIRHUNT_CHECK(problem.IsFeasible());
  AIRHUNT_CHECK(neighbours >= 1);
  out_.resize(n_);
  in_.resize(n_);
  std::vector<int> nodes;
  for (int v = 0; v < n_; ++v) {
    // Usable arcs only: nothing enters the start or leaves the end.
    nodes.clear();
    if (v != n_ - 1) {
      for (int w = 1; w < n_; ++w) {
        if (problem.ArcAllowed(v, w)) nodes.push_back(w);
      }
      std::sort(nodes.begin(), nodes.end(), [&](int a, int b) { return c(v, a) < c(v, b) || (c(v, a) == c(v, b) && a < b); });
      if (static_cast<int>(nodes.size()) > neighbours) nodes.resize(neighbours);
      out_[v] = nodes;
    }
    nodes.clear();
    if (v != 0) {
      for (int u = 0; u < n_ - 1; ++u) {
        if (problem.ArcAllowed(u, v)) nodes.push_back(u);
      }
      std::sort(nodes.begin(), nodes.end(), [&](int a, int b) { return c(a, v) < c(b, v) || (c(a, v) == c(b, v) && a < b); });
      if (static_cast<int>(nodes.size()) > neighbours) nodes.resize(neighbours);
      in_[v] = nodes;
    }
  }
  k_ = std::max(1, neighbours);
  out_arcs_.assign(static_cast<std::size_t>(n_) * k_, Arc{});
  in_arcs_.assign(static_cast<std::size_t>(n_) * k_, Arc{});
  out_count_.assign(n_, 0);
  in_count_.assign(n_, 0);
  for (int v = 0; v < n_; ++v) {
    for (int w : out_[v]) out_arcs_[static_cast<std::size_t>(v) * k_ + out_count_[v]++] = Arc{w, c(v, w)};
    for (int u : in_[v]) in_arcs_[static_cast<std::size_t>(v) * k_ + in_count_[v]++] = Arc{u, c(u, v)};
  }
  pos_.assign(n_, 0);
  fwd_.assign(n_, 0.0);
  bwd_.assign(n_, 0.0);
  queue_.Reset(n_);
}

void CandidateSearch::SetOrder(const std::vector<int>& order) {
  AIRHUNT_CHECK(CheckOrder(problem_, order).ok());
  order_ = order;
  Rebuild(0, n_ - 1);
  cost_ = OrderCost(problem_, order_);
  queue_.Reset(n_);
  for (int p = 0; p < n_; ++p) queue_.Push(order_[p]);
}

void CandidateSearch::Restore(const std::vector<int>& order, double cost) {
  order_ = order;
  Rebuild(0, n_ - 1);
  cost_ = cost;
  queue_.Clear();
}

double CandidateSearch::RecomputeCost() {
  cost_ = OrderCost(problem_, order_);
  return cost_;
}

void CandidateSearch::Rebuild(int from, int to) {
  for (int p = from; p <= to; ++p) pos_[order_[p]] = p;
  // Prefix sums from the first changed arc on (the one entering order[from]).
  const int lo = std::max(0, from - 1);
  for (int p = lo; p + 1 < n_; ++p) {
    fwd_[p + 1] = fwd_[p] + c(order_[p], order_[p + 1]);
    bwd_[p + 1] = bwd_[p] + c(order_[p + 1], order_[p]);
  }
}

double CandidateSearch::ReversalDelta(int s, int e) const {
  const int* o = order_.data();
  return c(o[s - 1], o[e]) + c(o[s], o[e + 1]) - c(o[s - 1], o[s]) - c(o[e], o[e + 1]) + Backward(s, e) -
         Forward(s, e);
}

bool CandidateSearch::ReversalFeasible(int s, int e) const {
  for (int p = s; p < e; ++p) {
    for (int w : problem_.ImmediateSuccessors(order_[p])) {
      if (pos_[w] <= e) return false;
    }
  }
  return true;
}

void CandidateSearch::ApplyReversal(int s, int e) {
  const double delta = ReversalDelta(s, e);
  for (int p : {s - 1, s, e, e + 1}) Touch(order_[p]);
  std::reverse(order_.begin() + s, order_.begin() + e + 1);
  Rebuild(s, e);
  cost_ += delta;
}

bool CandidateSearch::CanSwap(int s, int e, int k) const {
  // A precedence between the two segments has an immediate one crossing them, because the order
  // is feasible; look from the shorter side.
  if (e - s + 1 <= k - e) {
    for (int p = s; p <= e; ++p) {
      for (int w : problem_.ImmediateSuccessors(order_[p])) {
        if (pos_[w] > e && pos_[w] <= k) return false;
      }
    }
    return true;
  }
  for (int p = e + 1; p <= k; ++p) {
    for (int u : problem_.ImmediatePredecessors(order_[p])) {
      if (pos_[u] >= s && pos_[u] <= e) return false;
    }
  }
  return true;
}

double CandidateSearch::MoveDelta(int s, int e, int q, bool reversed) const {
  const int* o = order_.data();
  const int a = o[s - 1];
  const int b = o[e + 1];
  const int x = o[s];
  const int y = o[e];
  const int head = reversed ? y : x;
  const int tail = reversed ? x : y;
  double delta = c(a, b) + c(o[q], head) + c(tail, o[q + 1]) - c(a, x) - c(y, b) - c(o[q], o[q + 1]);
  if (reversed) delta += Backward(s, e) - Forward(s, e);
  return delta;
}

bool CandidateSearch::MoveFeasible(int s, int e, int q, bool reversed) const {
  if (reversed && e > s && !ReversalFeasible(s, e)) return false;
  return q > e ? CanSwap(s, e, q) : CanSwap(q + 1, s - 1, e);
}

void CandidateSearch::ApplyMove(int s, int e, int q, bool reversed) {
  const double delta = MoveDelta(s, e, q, reversed);
  for (int p : {s - 1, s, e, e + 1, q, q + 1}) Touch(order_[p]);
  const auto o = order_.begin();
  const int len = e - s + 1;
  if (q > e) {
    std::rotate(o + s, o + e + 1, o + q + 1);
    if (reversed) std::reverse(o + q + 1 - len, o + q + 1);
    Rebuild(s, q);
  } else {
    std::rotate(o + q + 1, o + s, o + e + 1);
    if (reversed) std::reverse(o + q + 1, o + q + 1 + len);
    Rebuild(q + 1, e);
  }
  cost_ += delta;
}

bool CandidateSearch::TryMove(int s, int e, int q, bool reversed) {
  const double delta = MoveDelta(s, e, q, reversed);
  if (delta >= need_) {
    if (collect_ && delta < first_.delta && MoveFeasible(s, e, q, reversed)) first_ = {false, s, e, q, reversed, delta};
    return false;
  }
  if (!MoveFeasible(s, e, q, reversed)) return false;
  ApplyMove(s, e, q, reversed);
  return true;
}

bool CandidateSearch::TryReversal(int s, int e) {
  const double delta = ReversalDelta(s, e);
  if (delta >= need_) {
    if (collect_ && delta < first_.delta && ReversalFeasible(s, e)) first_ = {true, s, e, 0, false, delta};
    return false;
  }
  if (!ReversalFeasible(s, e)) return false;
  ApplyReversal(s, e);
  return true;
}

bool CandidateSearch::SearchReversal(int p) {
  const int v = order_[p];
  if (p <= n_ - 4) {  // v = o[s-1] gets the new arc v -> o[e]
    const double old_arc = c(v, order_[p + 1]);
    for (const Arc& arc : OutArcs(v)) {
      if (arc.cost >= old_arc) break;
      const int w = arc.node;
      const int q = pos_[w];
      if (q <= p + 1 || q > n_ - 2) continue;
      if (TryReversal(p + 1, q)) return true;
    }
  }
  if (p >= 3) {  // v = o[e+1] gets the new arc o[s] -> v
    const double old_arc = c(order_[p - 1], v);
    for (const Arc& arc : InArcs(v)) {
      if (arc.cost >= old_arc) break;
      const int u = arc.node;
      const int q = pos_[u];
      if (q < 1 || q >= p - 1) continue;
      if (TryReversal(q, p - 1)) return true;
    }
  }
  return false;
}

bool CandidateSearch::SearchOrOpt(int p) {
  if (p < 1 || p > n_ - 2) return false;
  const double eps = kRelativeMoveEpsilon * (1.0 + cost_);
  const int* o = order_.data();
  for (int len = 1; len <= max_segment_; ++len) {
    for (int side = 0; side < (len == 1 ? 1 : 2); ++side) {
      // side 0: o[p] starts the segment; side 1: o[p] ends it.
      const int s = side == 0 ? p : p - len + 1;
      const int e = s + len - 1;
      if (s < 1 || e > n_ - 2) continue;
      const int x = o[s];
      const int y = o[e];
      const double gain = c(o[s - 1], x) + c(y, o[e + 1]) - c(o[s - 1], o[e + 1]);
      if (gain <= eps) continue;
      const auto outside = [&](int q) { return q >= 0 && q <= n_ - 2 && (q < s - 1 || q > e); };
      // New arc w -> v (v first in the moved segment) or v -> w (v last), cheaper than the gain.
      const bool v_is_x = side == 0;
      const bool v_is_y = side == 1 || len == 1;
      if (v_is_x) {
        for (const Arc& arc : InArcs(x)) {
          if (arc.cost >= gain) break;
          const int w = arc.node;
          if (outside(pos_[w]) && TryMove(s, e, pos_[w], false)) return true;
        }
        if (len > 1) {
          for (const Arc& arc : OutArcs(x)) {
            if (arc.cost >= gain) break;
            const int w = arc.node;
            if (outside(pos_[w] - 1) && TryMove(s, e, pos_[w] - 1, true)) return true;
          }
        }
      }
      if (v_is_y) {
        for (const Arc& arc : OutArcs(y)) {
          if (arc.cost >= gain) break;
          const int w = arc.node;
          if (outside(pos_[w] - 1) && TryMove(s, e, pos_[w] - 1, false)) return true;
        }
        if (len > 1) {
          for (const Arc& arc : InArcs(y)) {
            if (arc.cost >= gain) break;
            const int w = arc.node;
            if (outside(pos_[w]) && TryMove(s, e, pos_[w], true)) return true;
          }
        }
      }
    }
  }
  return false;
}

bool CandidateSearch::SearchSegmentSwap(int p) {
  const double eps = kRelativeMoveEpsilon * (1.0 + cost_);
  const int v = order_[p];
  const auto try_after = [&](int s, int e, int lo, int hi) {
    // Segment order[s..e] goes after order[k] for some k in [lo, hi], k chosen by candidates of
    // its end nodes (the arc into its new head or out of its new tail). As in the Or-opt search,
    // the new arc at the candidate must cost less than cutting the segment out saves (the
    // lists are sorted, so the scan stops at the first one that does not).
    const int x = order_[s];
    const int y = order_[e];
    const double gain = c(order_[s - 1], x) + c(y, order_[e + 1]) - c(order_[s - 1], order_[e + 1]);
    if (gain <= eps) return false;
    for (const Arc& arc : InArcs(x)) {
      if (arc.cost >= gain) break;
      const int u = arc.node;
      const int k = pos_[u];
      if (k >= lo && k <= hi && TryMove(s, e, k, false)) return true;
    }
    for (const Arc& arc : OutArcs(y)) {
      if (arc.cost >= gain) break;
      const int w = arc.node;
      const int k = pos_[w] - 1;
      if (k >= lo && k <= hi && TryMove(s, e, k, false)) return true;
    }
    if (e > s) {
      for (const Arc& arc : InArcs(y)) {
        if (arc.cost >= gain) break;
        const int u = arc.node;
        const int k = pos_[u];
        if (k >= lo && k <= hi && TryMove(s, e, k, true)) return true;
      }
      for (const Arc& arc : OutArcs(x)) {
        if (arc.cost >= gain) break;
        const int w = arc.node;
        const int k = pos_[w] - 1;
        if (k >= lo && k <= hi && TryMove(s, e, k, true)) return true;
      }
    }
    return false;
  };
  if (p <= n_ - 4) {  // new arc v -> w = order[q]: order[p+1..q-1] moves behind order[q..k]
    const double old_arc = c(v, order_[p + 1]);
    for (const Arc& arc : OutArcs(v)) {
      if (arc.cost >= old_arc) break;
      const int w = arc.node;
      const int q = pos_[w];
      if (q <= p + 1 || q > n_ - 2) continue;
      if (try_after(p + 1, q - 1, q, n_ - 2)) return true;
    }
  }
  if (p >= 3) {  // new arc u = order[q] -> v: order[q+1..p-1] moves in front of order[i..q]
    const double old_arc = c(order_[p - 1], v);
    for (const Arc& arc : InArcs(v)) {
      if (arc.cost >= old_arc) break;
      const int u = arc.node;
      const int q = pos_[u];
      if (q < 1 || q >= p - 1) continue;
      if (try_after(q + 1, p - 1, 0, q - 1)) return true;
    }
  }
  return false;
}

bool CandidateSearch::SearchAt(int p) {
  return SearchReversal(p) || SearchOrOpt(p) || (segment_swaps_ && SearchSegmentSwap(p));
}

bool CandidateSearch::Search(int v) {
  const double eps = kRelativeMoveEpsilon * (1.0 + cost_);
  need_ = -eps;
  collect_ = chain_max_delta_ > 0.0;
  first_.delta = chain_max_delta_;
  const bool found = SearchAt(pos_[v]);
  collect_ = false;
  if (found || first_.delta >= chain_max_delta_) return found;
  // Chain: the best non-improving move found above, followed by a move at one of the nodes next
  // to its new arcs that more than pays for it; undone when there is none.
  const Move first = first_;
  saved_order_ = order_;
  saved_pos_ = pos_;
  saved_fwd_ = fwd_;
  saved_bwd_ = bwd_;
  const double saved_cost = cost_;
  record_ = true;
  touched_count_ = 0;
  if (first.reversal) {
    ApplyReversal(first.s, first.e);
  } else {
    ApplyMove(first.s, first.e, first.q, first.reversed);
  }
  const int first_touched = touched_count_;
  need_ = -first.delta - eps;
  bool chained = false;
  for (int t = 0; t < first_touched && !chained; ++t) chained = SearchAt(pos_[touched_[t]]);
  record_ = false;
  if (!chained) {
    order_.swap(saved_order_);
    pos_.swap(saved_pos_);
    fwd_.swap(saved_fwd_);
    bwd_.swap(saved_bwd_);
    cost_ = saved_cost;
    return false;
  }
  for (int t = 0; t < touched_count_; ++t) queue_.Push(touched_[t]);
  return true;
}

std::int64_t CandidateSearch::Optimize(const Deadline& deadline) {
  std::int64_t moves = 0;
  std::int64_t searched = 0;
  while (!queue_.Empty()) {
    if ((++searched & 255) == 0 && deadline.Expired()) break;
    const int v = queue_.Pop();
    if (Search(v)) {
      ++moves;
      queue_.Push(v);
    }
  }
  return moves;
}

bool CandidateSearch::Kick(Rng& rng, int max_length) {
  if (n_ < 4) return false;
  const int len = std::max(1, max_length);
  for (int attempt = 0; attempt < 20; ++attempt) {
    const int s = static_cast<int>(rng.UniformInt(1, n_ - 3));
    const int e = std::min(n_ - 3, s + static_cast<int>(rng.UniformInt(1, len)) - 1);
    const int k = std::min(n_ - 2, e + static_cast<int>(rng.UniformInt(1, len)));
    if (k <= e || !CanSwap(s, e, k)) continue;
    ApplyMove(s, e, k, false);
    return true;
  }
  return false;
}

}  // namespace airhunt::sop
