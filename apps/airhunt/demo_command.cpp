// `airhunt demo`: the furthest capability that exists. For now: solve the bundled SOP instance and
// print the tour. (Later issues make it run an episode.)
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "airhunt/core/clock.hpp"
#include "airhunt/sop/solver.hpp"
#include "airhunt/sop/tsplib.hpp"
#include "command.hpp"

namespace airhunt::app {
namespace {

struct DemoFlags {
  std::string file = std::string(AIRHUNT_SOURCE_DIR) + "/data/sop/ESC12.sop";
  double time_limit_s = 1.0;
};

int RunDemo(const DemoFlags& flags) {
  Result<sop::SopProblem> problem = sop::ReadSopFile(flags.file);
  if (!problem.ok()) return ReportError(problem.status());
  sop::SopOptions options;
  options.time_limit_s = flags.time_limit_s;
  if (const std::string why = options.Validate(); !why.empty()) return ReportError(InvalidArgument(why));
  const SteadyClock clock;
  Result<sop::SopResult> solved = sop::SolveSop(*problem, options, clock);
  if (!solved.ok()) return ReportError(solved.status());
  const sop::SopResult& r = *solved;
  std::cout << "AirHunt demo: Sequential Ordering Problem (the global-tour solver of the planner)\n";
  std::cout << "  instance   " << flags.file << "\n";
  std::cout << "  nodes      " << problem->size() << " (start 0, end " << problem->end() << "), "
            << problem->ClosedPrecedenceCount() << " precedence pairs after closure\n";
  if (r.status == sop::SopStatus::kInfeasible) {
    std::cout << "  result     infeasible: " << r.message << "\n";
    return kExitFailure;
  }
  if (r.order.empty()) {
    std::cout << "  result     no tour found within " << flags.time_limit_s << " s\n";
    return kExitFailure;
  }
  std::cout << "  tour       ";
  for (std::size_t k = 0; k < r.order.size(); ++k) std::cout << (k ? " -> " : "") << r.order[k];
  std::cout << "\n  cost       " << sop::FormatCost(r.cost) << "\n";
  std::cout << "  optimal    " << (r.proven_optimal ? "yes (proven by the exact DP)" : "not proven") << "\n";
  std::printf("  solved in  %.2f ms by %s\n", r.elapsed_s * 1000.0, sop::SopAlgorithmName(r.algorithm));
  return kExitOk;
}

}  // namespace

void AddDemoCommand(CLI::App& app, Action* action) {
  auto flags = std::make_shared<DemoFlags>();
  CLI::App* cmd = app.add_subcommand("demo", "Run the demo: for now, solve a bundled SOP instance and print the tour");
  cmd->add_option("--file", flags->file, "SOP file to solve instead of the bundled one")->capture_default_str();
  cmd->add_option("--time-limit", flags->time_limit_s, "time budget [s]")->capture_default_str();
  cmd->callback([action, flags] { *action = [flags] { return RunDemo(*flags); }; });
}

}  // namespace airhunt::app
