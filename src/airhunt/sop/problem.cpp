#include "airhunt/sop/problem.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <queue>
#include <sstream>

namespace airhunt::sop {

Result<SopProblem> SopProblem::Create(int n, std::vector<double> costs, std::vector<Precedence> precedences,
                                      std::string name) {
  if (n < 1) return InvalidArgument("SOP problem: n must be >= 1, got " + std::to_string(n));
  if (n > 1 << 16) return InvalidArgument("SOP problem: n must be <= 65536, got " + std::to_string(n));
  const std::size_t nn = static_cast<std::size_t>(n) * static_cast<std::size_t>(n);
  if (costs.size() != nn) {
    return InvalidArgument("SOP problem: cost matrix has " + std::to_string(costs.size()) +
                           " entries, expected n*n = " + std::to_string(nn));
  }
  for (std::size_t k = 0; k < nn; ++k) {
    const double c = costs[k];
    if (!std::isfinite(c) || c < 0.0) {
      std::ostringstream os;
      os << "SOP problem: cost(" << k / n << ", " << k % n << ") = " << c
         << " is invalid (costs must be finite and >= 0)";
      return InvalidArgument(os.str());
    }
  }
  // Every tour's cost (and every partial sum the solvers form) is at most the sum of each row's
  // largest cost; weights of 1e308 made it inf, and the solvers then reported "infeasible".
  constexpr double kMaxTourCostBound = 1e300;
  double bound = 0.0;
  for (int i = 0; i < n; ++i) {
    const auto row = costs.begin() + static_cast<std::ptrdiff_t>(i) * n;
    bound += *std::max_element(row, row + n);
  }
  if (!(bound <= kMaxTourCostBound)) {
    std::ostringstream os;
    os << "SOP problem: costs too large: the largest cost of each row sums to " << bound << ", above " << kMaxTourCostBound
       << ", so a tour's cost could overflow; scale the weights down";
    return InvalidArgument(os.str());
  }
  for (std::size_t k = 0; k < precedences.size(); ++k) {
    const Precedence& p = precedences[k];
    if (p.before < 0 || p.before >= n || p.after < 0 || p.after >= n) {
      return InvalidArgument("SOP problem: precedence #" + std::to_string(k) + " (" + std::to_string(p.before) +
                             " before " + std::to_string(p.after) + ") names a node outside [0, " +
                             std::to_string(n) + ")");
    }
  }
  SopProblem problem;
  problem.n_ = n;
  problem.name_ = std::move(name);
  problem.costs_ = std::move(costs);
  problem.precedences_ = std::move(precedences);
  problem.Close();
  return problem;
}

void SopProblem::Close() {
  const int n = n_;
  words_ = (n + 63) / 64;
  // Direct predecessor lists, implicit start/end constraints included.
  std::vector<std::vector<int>> direct_pred(n);
  for (const Precedence& p : precedences_) direct_pred[p.after].push_back(p.before);
  if (n > 1) {
    for (int v = 1; v < n; ++v) direct_pred[v].push_back(0);
    for (int v = 0; v < n - 1; ++v) direct_pred[n - 1].push_back(v);
  }
  for (auto& list : direct_pred) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  std::vector<std::vector<int>> direct_succ(n);
  std::vector<int> indegree(n, 0);
  for (int v = 0; v < n; ++v) {
    for (int p : direct_pred[v]) direct_succ[p].push_back(v);
    indegree[v] = static_cast<int>(direct_pred[v].size());
  }
  // Kahn's algorithm; whatever is left over lies on or behind a cycle.
  std::vector<int> topo;
  topo.reserve(n);
  for (int v = 0; v < n; ++v) {
    if (indegree[v] == 0) topo.push_back(v);
  }
  for (std::size_t head = 0; head < topo.size(); ++head) {
    for (int s : direct_succ[topo[head]]) {
      if (--indegree[s] == 0) topo.push_back(s);
    }
  }
  if (static_cast<int>(topo.size()) != n) {
    // Every left-over node has a left-over predecessor: walk predecessors until a node repeats.
    std::vector<char> left(n, 1);
    for (int v : topo) left[v] = 0;
    int v = 0;
    while (!left[v]) ++v;
    std::vector<int> seen_at(n, -1);
    std::vector<int> walk;
    while (seen_at[v] < 0) {
      seen_at[v] = static_cast<int>(walk.size());
      walk.push_back(v);
      int next = -1;
      for (int p : direct_pred[v]) {
        if (left[p]) {
          next = p;
          break;
        }
      }
      v = next;
    }
    // walk[seen_at[v]..] is the cycle in predecessor direction; reverse it into "before" order.
    std::vector<int> cyc(walk.begin() + seen_at[v], walk.end());
    std::reverse(cyc.begin(), cyc.end());
    std::rotate(cyc.begin(), std::min_element(cyc.begin(), cyc.end()), cyc.end());
    cyc.push_back(cyc.front());
    cycle_ = std::move(cyc);
    pred_bits_.assign(static_cast<std::size_t>(n) * words_, 0);
    reduced_pred_.assign(n, {});
    reduced_succ_.assign(n, {});
    return;
  }
  pred_bits_.assign(static_cast<std::size_t>(n) * words_, 0);
  const auto row = [&](int v) { return &pred_bits_[static_cast<std::size_t>(v) * words_]; };
  for (int v : topo) {
    std::uint64_t* dst = row(v);
    for (int p : direct_pred[v]) {
      const std::uint64_t* src = row(p);
      for (int w = 0; w < words_; ++w) dst[w] |= src[w];
      dst[p >> 6] |= std::uint64_t{1} << (p & 63);
    }
  }
  closed_count_ = 0;
  reduced_pred_.assign(n, {});
  reduced_succ_.assign(n, {});
  std::vector<std::uint64_t> covered(words_);
  for (int v = 0; v < n; ++v) {
    const std::uint64_t* pv = row(v);
    std::fill(covered.begin(), covered.end(), 0);
    for (int w = 0; w < words_; ++w) {
      closed_count_ += std::popcount(pv[w]);
      for (std::uint64_t bits = pv[w]; bits != 0; bits &= bits - 1) {
        const int q = w * 64 + std::countr_zero(bits);
        const std::uint64_t* pq = row(q);
        for (int u = 0; u < words_; ++u) covered[u] |= pq[u];
      }
    }
    for (int w = 0; w < words_; ++w) {
      for (std::uint64_t bits = pv[w] & ~covered[w]; bits != 0; bits &= bits - 1) {
        const int p = w * 64 + std::countr_zero(bits);
        reduced_pred_[v].push_back(p);
        reduced_succ_[p].push_back(v);
      }
    }
  }
}

std::string SopProblem::InfeasibilityReason() const {
  if (cycle_.empty()) return "";
  std::string text = "precedence cycle ";
  for (std::size_t k = 0; k < cycle_.size(); ++k) {
    if (k > 0) text += " -> ";
    text += std::to_string(cycle_[k]);
  }
  return text;
}

std::vector<int> RepairOrder(const SopProblem& problem, const std::vector<int>& hint) {
  if (!problem.IsFeasible()) return {};
  const int n = problem.size();
  // rank[v]: where v should go; unmentioned nodes after every mentioned one, in id order.
  std::vector<int> rank(n, -1);
  int next = 0;
  for (int v : hint) {
    if (v >= 0 && v < n && rank[v] < 0) rank[v] = next++;
  }
  for (int v = 0; v < n; ++v) {
    if (rank[v] < 0) rank[v] = next++;
  }
  rank[problem.start()] = -1;        // the start first ...
  rank[problem.end()] = next;        // ... and the end last, whatever the hint says
  // Kahn's algorithm on the reduced relation, always taking the ready node of lowest rank.
  std::vector<int> waiting(n, 0);
  for (int v = 0; v < n; ++v) waiting[v] = static_cast<int>(problem.ImmediatePredecessors(v).size());
  using Item = std::pair<int, int>;  // (rank, node)
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> ready;
  for (int v = 0; v < n; ++v) {
    if (waiting[v] == 0 && v != problem.end()) ready.emplace(rank[v], v);
  }
  std::vector<int> order;
  order.reserve(n);
  while (!ready.empty()) {
    const int v = ready.top().second;
    ready.pop();
    order.push_back(v);
    for (int s : problem.ImmediateSuccessors(v)) {
      if (--waiting[s] == 0 && s != problem.end()) ready.emplace(rank[s], s);
    }
  }
  order.push_back(problem.end());
  return order;
}

Status CheckOrder(const SopProblem& problem, const std::vector<int>& order) {
  const int n = problem.size();
  if (static_cast<int>(order.size()) != n) {
    return InvalidArgument("order has " + std::to_string(order.size()) + " nodes, expected " + std::to_string(n));
  }
  std::vector<int> position(n, -1);
  for (int k = 0; k < n; ++k) {
    const int v = order[k];
    if (v < 0 || v >= n) return InvalidArgument("order[" + std::to_string(k) + "] = " + std::to_string(v) + " is out of range");
    if (position[v] >= 0) return InvalidArgument("node " + std::to_string(v) + " appears twice in the order");
    position[v] = k;
  }
  if (order.front() != problem.start()) return InvalidArgument("order does not start at node 0");
  if (order.back() != problem.end()) return InvalidArgument("order does not end at node " + std::to_string(n - 1));
  if (!problem.IsFeasible()) return InvalidArgument("problem is infeasible: " + problem.InfeasibilityReason());
  for (int v = 0; v < n; ++v) {
    for (int p : problem.ImmediatePredecessors(v)) {
      if (position[p] > position[v]) {
        return InvalidArgument("precedence violated: node " + std::to_string(p) + " must come before node " +
                               std::to_string(v));
      }
    }
  }
  for (const Precedence& p : problem.precedences()) {
    if (position[p.before] > position[p.after]) {
      return InvalidArgument("precedence violated: node " + std::to_string(p.before) + " must come before node " +
                             std::to_string(p.after));
    }
  }
  return Status::Ok();
}

double OrderCost(const SopProblem& problem, const std::vector<int>& order) {
  double total = 0.0;
  for (std::size_t k = 1; k < order.size(); ++k) total += problem.cost(order[k - 1], order[k]);
  return total;
}

}  // namespace airhunt::sop
