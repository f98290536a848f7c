#include "airhunt/sop/exact_solver.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <memory>
#include <sstream>

namespace airhunt::sop {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// One layer of the DP under construction: distinct sets (with their eligible-extension bitsets)
// in an open-addressing table, and the (set, last) states attached to each set.
class Layer {
 public:
  explicit Layer(int words) : words_(words) { Rehash(1024); }

  [[nodiscard]] int set_count() const { return static_cast<int>(head_.size()); }
  [[nodiscard]] const std::uint64_t* Set(int s) const { return &bits_[static_cast<std::size_t>(s) * 2 * words_]; }
  [[nodiscard]] const std::uint64_t* Eligible(int s) const { return Set(s) + words_; }
  std::uint64_t* MutableSet(int s) { return &bits_[static_cast<std::size_t>(s) * 2 * words_]; }

  // Finds `set`, or inserts it (then *inserted is true and the caller fills the eligible bits).
  int FindOrInsert(const std::uint64_t* set, bool* inserted) {
    if (2 * (head_.size() + 1) > slots_.size()) Rehash(slots_.size() * 2);
    std::size_t mask = slots_.size() - 1;
    std::size_t h = Hash(set) & mask;
    while (true) {
      const int s = slots_[h];
      if (s < 0) break;
      if (std::memcmp(Set(s), set, sizeof(std::uint64_t) * words_) == 0) {
        *inserted = false;
        return s;
      }
      h = (h + 1) & mask;
    }
    const int s = static_cast<int>(head_.size());
    slots_[h] = s;
    bits_.resize(bits_.size() + 2 * words_);
    std::memcpy(MutableSet(s), set, sizeof(std::uint64_t) * words_);
    head_.push_back(-1);
    rem_in_.push_back(0.0);
    rem_out_.push_back(0.0);
    *inserted = true;
    return s;
  }

  [[nodiscard]] std::size_t Bytes() const {
    return bits_.capacity() * 8 + slots_.capacity() * 4 + head_.capacity() * 4 + rem_in_.capacity() * 16 +
           state_last_.capacity() * 4 + state_parent_.capacity() * 4 + state_cost_.capacity() * 8 +
           state_next_.capacity() * 4;
  }

  void AddState(int set, int last, double cost, int parent) {
    const int id = static_cast<int>(state_last_.size());
    state_last_.push_back(last);
    state_parent_.push_back(parent);
    state_cost_.push_back(cost);
    state_next_.push_back(head_[set]);
    head_[set] = id;
  }

  std::vector<int> head_;        // first state of each set (linked through state_next_)
  std::vector<double> rem_in_;   // sum of cheapest in-arcs of the nodes not in the set
  std::vector<double> rem_out_;  // sum of cheapest out-arcs of the nodes not in the set
  std::vector<int> state_last_;
  std::vector<int> state_parent_;
  std::vector<double> state_cost_;
  std::vector<int> state_next_;

 private:
  [[nodiscard]] std::size_t Hash(const std::uint64_t* set) const {
    std::uint64_t h = 0x9E3779B97F4A7C15ULL;
    for (int w = 0; w < words_; ++w) {
      h ^= set[w] + 0x9E3779B97F4A7C15ULL + (h << 6) + (h >> 2);
      h *= 0xBF58476D1CE4E5B9ULL;
    }
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
  void Rehash(std::size_t capacity) {
    slots_.assign(capacity, -1);
    const std::size_t mask = capacity - 1;
    for (int s = 0; s < set_count(); ++s) {
      std::size_t h = Hash(Set(s)) & mask;
      while (slots_[h] >= 0) h = (h + 1) & mask;
      slots_[h] = s;
    }
  }

  int words_;
  std::vector<std::uint64_t> bits_;
  std::vector<int> slots_;
};

struct DpConfig {
  int beam_width = 0;  // 0: exact
  double memory_limit_bytes = kInf;
  double prune_relative_tolerance = 1e-9;
  double upper_bound = kInf;
};

struct DpOutcome {
  ExactStatus status = ExactStatus::kTimeLimit;
  double cost = kInf;
  std::vector<int> order;
  std::int64_t states = 0;
  double peak_bytes = 0.0;
};

DpOutcome RunLayeredDp(const SopProblem& problem, const DpConfig& config, const Deadline& deadline) {
  DpOutcome out;
  const int n = problem.size();
  if (!problem.IsFeasible()) {
    out.status = ExactStatus::kInfeasible;
    return out;
  }
  if (n <= 2) {
    out.order.resize(n);
    for (int v = 0; v < n; ++v) out.order[v] = v;
    out.cost = OrderCost(problem, out.order);
    out.status = out.cost < config.upper_bound ? ExactStatus::kOptimal : ExactStatus::kBoundIsOptimal;
    if (out.status == ExactStatus::kBoundIsOptimal) out.order.clear();
    return out;
  }
  const int W = problem.words();
  const int end = n - 1;
  // Cheapest in-arc / out-arc of each inner node over arcs that can appear in a path whose first
  // arc has already been taken (the start is not a source of later arcs), for the lower bound.
  std::vector<double> min_in(n, kInf), min_out(n, kInf);
  for (int v = 1; v < n; ++v) {
    for (int u = 1; u < n - 1; ++u) {
      if (u != v && problem.ArcAllowed(u, v)) min_in[v] = std::min(min_in[v], problem.cost(u, v));
    }
  }
  for (int u = 1; u < n - 1; ++u) {
    for (int v = 1; v < n; ++v) {
      if (u != v && problem.ArcAllowed(u, v)) min_out[u] = std::min(min_out[u], problem.cost(u, v));
    }
  }
  // Inner nodes with no allowed arcs at all cannot happen for n > 2 (u -> end is always allowed).
  double total_in = 0.0, total_out = 0.0;
  for (int v = 1; v < n - 1; ++v) {
    total_in += min_in[v];
    total_out += min_out[v];
  }
  const bool bounded = std::isfinite(config.upper_bound);
  const double prune_at = config.upper_bound - std::abs(config.upper_bound) * config.prune_relative_tolerance;

  // Persistent per-layer (last, parent) of every state, for reconstructing the path.
  std::vector<std::vector<int>> layer_last, layer_parent;
  double persistent_bytes = 0.0;

  auto current = std::make_unique<Layer>(W);
  {
    std::vector<std::uint64_t> start_set(W, 0);
    start_set[0] = 1;  // the start node is visited
    bool inserted = false;
    const int s = current->FindOrInsert(start_set.data(), &inserted);
    std::uint64_t* eligible = current->MutableSet(s) + W;
    for (int v = 1; v < n - 1; ++v) {
      const std::uint64_t* pred = problem.PredecessorBits(v);
      bool ok = true;
      for (int w = 0; w < W && ok; ++w) ok = (pred[w] & ~start_set[w]) == 0;
      if (ok) eligible[v >> 6] |= std::uint64_t{1} << (v & 63);
    }
    current->rem_in_[s] = total_in;
    current->rem_out_[s] = total_out;
    current->AddState(s, 0, 0.0, -1);
  }
  std::vector<std::uint64_t> next_set(W);
  const int inner = n - 2;
  for (int depth = 0; depth < inner; ++depth) {
    auto next = std::make_unique<Layer>(W);
    const bool last_layer = depth + 1 == inner;
    for (int s = 0; s < current->set_count(); ++s) {
      if ((s & 15) == 0) {
        if (deadline.Expired()) {
          out.status = ExactStatus::kTimeLimit;
          return out;
        }
        const double bytes = persistent_bytes + static_cast<double>(current->Bytes() + next->Bytes());
        out.peak_bytes = std::max(out.peak_bytes, bytes);
        if (bytes > config.memory_limit_bytes) {
          out.status = ExactStatus::kMemoryLimit;
          return out;
        }
      }
      if (current->head_[s] < 0) continue;
      const std::uint64_t* set = current->Set(s);
      const std::uint64_t* eligible = current->Eligible(s);
      for (int w = 0; w < W; ++w) {
        for (std::uint64_t bits = eligible[w]; bits != 0; bits &= bits - 1) {
          const int v = w * 64 + std::countr_zero(bits);
          double best = kInf;
          int best_state = -1;
          for (int st = current->head_[s]; st >= 0; st = current->state_next_[st]) {
            const double g = current->state_cost_[st];
            if (g == kInf) continue;  // dropped by the beam
            const double c = g + problem.cost(current->state_last_[st], v);
            if (c < best) {
              best = c;
              best_state = st;
            }
          }
          if (best_state < 0) continue;
          const double rem_in = current->rem_in_[s] - min_in[v];
          const double rem_out = current->rem_out_[s] - min_out[v];
          if (bounded) {
            const double bound =
                last_layer ? problem.cost(v, end) : std::max(rem_in + min_in[end], rem_out + min_out[v]);
            if (best + bound >= prune_at) continue;
          }
          std::memcpy(next_set.data(), set, sizeof(std::uint64_t) * W);
          next_set[v >> 6] |= std::uint64_t{1} << (v & 63);
          bool inserted = false;
          const int ns = next->FindOrInsert(next_set.data(), &inserted);
          if (inserted) {
            std::uint64_t* nel = next->MutableSet(ns) + W;
            std::memcpy(nel, eligible, sizeof(std::uint64_t) * W);
            nel[v >> 6] &= ~(std::uint64_t{1} << (v & 63));
            for (int x : problem.ImmediateSuccessors(v)) {
              if (x == end) continue;
              const std::uint64_t* pred = problem.PredecessorBits(x);
              bool ok = true;
              for (int u = 0; u < W && ok; ++u) ok = (pred[u] & ~next_set[u]) == 0;
              if (ok) nel[x >> 6] |= std::uint64_t{1} << (x & 63);
            }
            next->rem_in_[ns] = rem_in;
            next->rem_out_[ns] = rem_out;
          }
          next->AddState(ns, v, best, best_state);
        }
      }
    }
    out.states += static_cast<std::int64_t>(next->state_last_.size());
    if (config.beam_width > 0 && static_cast<int>(next->state_cost_.size()) > config.beam_width) {
      std::vector<double> sorted = next->state_cost_;
      std::nth_element(sorted.begin(), sorted.begin() + (config.beam_width - 1), sorted.end());
      const double threshold = sorted[config.beam_width - 1];
      // Keep states strictly below the threshold plus ties in creation order, up to the width.
      int kept = 0;
      for (double c : next->state_cost_) kept += c < threshold ? 1 : 0;
      for (double& c : next->state_cost_) {
        if (c < threshold) continue;
        if (c == threshold && kept < config.beam_width) {
          ++kept;
          continue;
        }
        c = kInf;
      }
    }
    // Keep (last, parent) of the finished layer; free the rest of it.
    layer_last.push_back(std::move(current->state_last_));
    layer_parent.push_back(std::move(current->state_parent_));
    persistent_bytes += 8.0 * static_cast<double>(layer_last.back().size());
    current = std::move(next);
    if (current->set_count() == 0) break;
  }
  // Close the path with the end node.
  double best = kInf;
  int best_state = -1;
  if (current->set_count() > 0) {
    for (int st = 0; st < static_cast<int>(current->state_cost_.size()); ++st) {
      const double g = current->state_cost_[st];
      if (g == kInf) continue;
      const double c = g + problem.cost(current->state_last_[st], end);
      if (c < best) {
        best = c;
        best_state = st;
      }
    }
  }
  if (best_state < 0 || (bounded && best >= prune_at)) {
    // Every state was pruned by the bound: nothing is cheaper than it. (Without a bound this cannot
    // happen for a feasible problem.)
    out.status = bounded ? ExactStatus::kBoundIsOptimal : ExactStatus::kInfeasible;
    return out;
  }
  layer_last.push_back(std::move(current->state_last_));
  layer_parent.push_back(std::move(current->state_parent_));
  std::vector<int> order(n);
  order[n - 1] = end;
  int st = best_state;
  for (int depth = static_cast<int>(layer_last.size()) - 1; depth >= 0; --depth) {
    order[depth] = layer_last[depth][st];
    st = layer_parent[depth][st];
  }
  out.order = std::move(order);
  out.cost = OrderCost(problem, out.order);
  out.status = ExactStatus::kOptimal;
  return out;
}

// Held-Karp over bitmasks of the inner nodes for small instances: a flat array indexed by
// (set, last) is several times faster than the hashed layers when most sets are reachable.
// Sets are visited in increasing numeric order, so every subset comes before its supersets.
constexpr int kArrayDpMaxInner = 18;
// Share of ordered node pairs above which the hashed layers are used even for small n.
constexpr double kArrayDpMaxDensity = 0.25;

DpOutcome RunArrayDp(const SopProblem& problem, const DpConfig& config, const Deadline& deadline) {
  DpOutcome out;
  const int n = problem.size();
  const int m = n - 2;
  const int end = n - 1;
  const std::size_t sets = std::size_t{1} << m;
  const double bytes = static_cast<double>(sets) * m * sizeof(double);
  out.peak_bytes = bytes;
  if (bytes > config.memory_limit_bytes) {
    out.status = ExactStatus::kMemoryLimit;
    return out;
  }
  std::vector<std::uint32_t> pred_mask(m, 0);  // inner predecessors of inner node v+1
  for (int v = 0; v < m; ++v) {
    for (int u = 0; u < m; ++u) {
      if (problem.MustPrecede(u + 1, v + 1)) pred_mask[v] |= 1U << u;
    }
  }
  std::vector<double> dp(sets * m, kInf);
  const auto at = [&](std::size_t set, int v) -> double& { return dp[set * m + v]; };
  for (int v = 0; v < m; ++v) {
    if (pred_mask[v] == 0) at(std::size_t{1} << v, v) = problem.cost(0, v + 1);
  }
  for (std::size_t set = 1; set < sets; ++set) {
    if ((set & 1023) == 0 && deadline.Expired()) {
      out.status = ExactStatus::kTimeLimit;
      return out;
    }
    const auto s32 = static_cast<std::uint32_t>(set);
    for (std::uint32_t lasts = s32; lasts != 0; lasts &= lasts - 1) {
      const int v = std::countr_zero(lasts);
      const double g = at(set, v);
      if (g == kInf) continue;
      const double* row = &problem.costs()[static_cast<std::size_t>(v + 1) * n + 1];
      for (std::uint32_t free = ~s32 & static_cast<std::uint32_t>(sets - 1); free != 0; free &= free - 1) {
        const int u = std::countr_zero(free);
        if ((pred_mask[u] & ~s32) != 0) continue;
        double& slot = at(set | (std::size_t{1} << u), u);
        const double c = g + row[u];
        if (c < slot) slot = c;
      }
    }
  }
  out.states = static_cast<std::int64_t>(sets) * m;
  const std::size_t full = sets - 1;
  double best = kInf;
  int last = -1;
  for (int v = 0; v < m; ++v) {
    const double c = at(full, v) + problem.cost(v + 1, end);
    if (c < best) {
      best = c;
      last = v;
    }
  }
  if (last < 0) {
    out.status = ExactStatus::kInfeasible;  // cannot happen for a feasible problem
    return out;
  }
  const bool bounded = std::isfinite(config.upper_bound);
  if (bounded && best >= config.upper_bound - std::abs(config.upper_bound) * config.prune_relative_tolerance) {
    out.status = ExactStatus::kBoundIsOptimal;
    return out;
  }
  // Walk back: the predecessor p of v in set S is one whose dp value plus the arc reproduces dp[S][v]
  // (the same floating-point expression that produced it).
  std::vector<int> order(n);
  order[0] = 0;
  order[n - 1] = end;
  std::size_t set = full;
  int v = last;
  for (int pos = m; pos >= 1; --pos) {
    order[pos] = v + 1;
    const std::size_t prev = set & ~(std::size_t{1} << v);
    if (prev == 0) break;
    int found = -1;
    for (std::uint32_t cand = static_cast<std::uint32_t>(prev); cand != 0; cand &= cand - 1) {
      const int p = std::countr_zero(cand);
      if (at(prev, p) != kInf && at(prev, p) + problem.cost(p + 1, v + 1) == at(set, v)) {
        found = p;
        break;
      }
    }
    AIRHUNT_CHECK(found >= 0);
    set = prev;
    v = found;
  }
  out.order = std::move(order);
  out.cost = OrderCost(problem, out.order);
  out.status = ExactStatus::kOptimal;
  return out;
}

}  // namespace

std::string ExactOptions::Validate() const {
  std::ostringstream os;
  if (!(memory_limit_mb > 0.0)) {
    os << "memory_limit_mb = " << memory_limit_mb << ": must be > 0";
  } else if (!(prune_relative_tolerance >= 0.0 && prune_relative_tolerance < 1e-3)) {
    os << "prune_relative_tolerance = " << prune_relative_tolerance << ": must be in [0, 1e-3)";
  }
  return os.str();
}

void VisitFields(FieldVisitor& v, ExactOptions& o) {
  v.Field("memory_limit_mb", &o.memory_limit_mb, "memory cap of the DP tables [MiB]");
  v.Field("prune_relative_tolerance", &o.prune_relative_tolerance, "relative tolerance of bound pruning");
}

const char* ExactStatusName(ExactStatus status) {
  switch (status) {
    case ExactStatus::kOptimal: return "optimal";
    case ExactStatus::kBoundIsOptimal: return "bound_is_optimal";
    case ExactStatus::kInfeasible: return "infeasible";
    case ExactStatus::kTimeLimit: return "time_limit";
    case ExactStatus::kMemoryLimit: return "memory_limit";
  }
  return "unknown";
}

ExactResult SolveSopExact(const SopProblem& problem, const ExactOptions& options, const Deadline& deadline,
                          double upper_bound) {
  DpConfig config;
  config.memory_limit_bytes = options.memory_limit_mb * 1024.0 * 1024.0;
  config.prune_relative_tolerance = options.prune_relative_tolerance;
  config.upper_bound = upper_bound;
  // The array pays for all 2^m * m entries (tens of MB of page faults at m = 18) whether reachable
  // or not; with many precedences only a few sets are closed and the hashed layers are cheaper.
  const int n = problem.size();
  const double pairs = 0.5 * static_cast<double>(n) * static_cast<double>(n - 1);
  const bool sparse = static_cast<double>(problem.ClosedPrecedenceCount()) < kArrayDpMaxDensity * pairs;
  const bool small = problem.IsFeasible() && n > 2 && n - 2 <= kArrayDpMaxInner && sparse;
  DpOutcome dp = small ? RunArrayDp(problem, config, deadline) : RunLayeredDp(problem, config, deadline);
  ExactResult result;
  result.status = dp.status;
  result.cost = dp.cost;
  result.order = std::move(dp.order);
  result.states = dp.states;
  result.peak_memory_mb = dp.peak_bytes / (1024.0 * 1024.0);
  return result;
}

std::vector<int> SolveSopBeam(const SopProblem& problem, int beam_width, const Deadline& deadline) {
  DpConfig config;
  config.beam_width = std::max(1, beam_width);
  DpOutcome dp = RunLayeredDp(problem, config, deadline);
  if (dp.status != ExactStatus::kOptimal) return {};
  return std::move(dp.order);
}

}  // namespace airhunt::sop
