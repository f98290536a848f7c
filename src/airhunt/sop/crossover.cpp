#include "airhunt/sop/crossover.hpp"

#include "airhunt/core/status.hpp"

namespace airhunt::sop {

std::vector<int> SharedArcCrossover(const SopProblem& problem, const std::vector<int>& a, const std::vector<int>& b) {
  const int n = problem.size();
  AIRHUNT_CHECK(problem.IsFeasible());
  AIRHUNT_CHECK(static_cast<int>(a.size()) == n && static_cast<int>(b.size()) == n);
  if (n <= 2) return a;
  std::vector<int> succ_a(n, -1);
  std::vector<int> succ_b(n, -1);
  for (int p = 0; p + 1 < n; ++p) {
    succ_a[a[p]] = a[p + 1];
    succ_b[b[p]] = b[p + 1];
  }
  std::vector<int> missing(n);
  for (int v = 0; v < n; ++v) missing[v] = static_cast<int>(problem.ImmediatePredecessors(v).size());
  std::vector<char> placed(n, 0);
  std::vector<int> ready;
  std::vector<int> child;
  child.reserve(n);
  const auto place = [&](int v) {
    placed[v] = 1;
    child.push_back(v);
    for (int s : problem.ImmediateSuccessors(v)) {
      if (--missing[s] == 0 && s != n - 1) ready.push_back(s);
    }
  };
  // The end node stays out of `ready`: it is appended last.
  const auto is_ready = [&](int v) { return v >= 0 && v != n - 1 && !placed[v] && missing[v] == 0; };
  place(0);
  int last = 0;
  while (static_cast<int>(child.size()) < n - 1) {
    int next = -1;
    const int x = succ_a[last];
    const int y = succ_b[last];
    if (x == y && is_ready(x)) {
      next = x;
    } else {
      const bool rx = is_ready(x);
      const bool ry = is_ready(y);
      if (rx && ry) {
        next = problem.cost(last, y) < problem.cost(last, x) ? y : x;
      } else if (rx) {
        next = x;
      } else if (ry) {
        next = y;
      }
    }
    if (next < 0) {
      for (int v : ready) {
        if (placed[v]) continue;
        if (next < 0 || problem.cost(last, v) < problem.cost(last, next) ||
            (problem.cost(last, v) == problem.cost(last, next) && v < next)) {
          next = v;
        }
      }
    }
    AIRHUNT_CHECK(next >= 0);  // a feasible problem always has a ready node until only the end is left
    place(next);
    last = next;
    // Drop placed nodes from `ready` now and then so the scans stay short.
    if (ready.size() > 2 * static_cast<std::size_t>(n)) {
      std::erase_if(ready, [&](int v) { return placed[v] != 0; });
    }
  }
  child.push_back(n - 1);
  return child;
}

}  // namespace airhunt::sop
