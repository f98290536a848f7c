#pragma once
/// @file
/// How sub-commands plug into `airhunt` (one file per sub-command, COLMAP/CLI11 style): each file
/// defines `void AddXCommand(CLI::App& app, Action* action)`, which declares its flags on a new
/// sub-command and, when that sub-command is chosen, stores the function to run in `*action`.
/// Commands are thin: flags and files in, library call, results out (stdout), logs to stderr.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <functional>
#include <string>

#include "airhunt/core/status.hpp"

namespace airhunt::app {

using Action = std::function<int()>;

/// Exit codes of the command-line contract (DESIGN.md §7).
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;

/// The check of every seed flag, added with `->transform(SeedCheck())`: decimal digits only, at
/// most 2^64 - 1, leading zeros dropped. CLI11 reads unsigned flags with strtoull in base 0,
/// which wraps "-1" to 2^64 - 1, saturates values past 2^64 and reads "0x10" as hex and "010" as
/// octal; the bad ones are refused (exit 2) naming the flag and the value.
const CLI::Validator& SeedCheck();

/// The check of every free-text flag (an instruction), added with `->check(TextCheck())`: the
/// text must be valid UTF-8, since it goes into prompts, JSON results and replays (issue 23:
/// `--instruction $'car \xff'` ended in "unexpected error"). Refused with exit 2 naming the flag.
const CLI::Validator& TextCheck();

/// How every JSON output of the CLI is written: a string that is not valid UTF-8 (it should not
/// reach here, see TextCheck) is written with U+FFFD instead of throwing mid-output.
inline constexpr nlohmann::json::error_handler_t kReplaceInvalidUtf8 = nlohmann::json::error_handler_t::replace;
inline std::string JsonText(const nlohmann::json& j, int indent = -1) {
  return j.dump(indent, ' ', false, kReplaceInvalidUtf8);
}

/// 2 for errors in what the user gave (bad file, bad key, missing file), 1 otherwise.
int ExitCodeFor(const Status& status);
/// Prints "airhunt: <message>" to stderr and returns ExitCodeFor(status).
int ReportError(const Status& status);

void AddVersionCommand(CLI::App& app, Action* action);
void AddSopCommand(CLI::App& app, Action* action);
void AddDemoCommand(CLI::App& app, Action* action);
void AddWorldCommand(CLI::App& app, Action* action);
void AddVlmCommand(CLI::App& app, Action* action);
void AddFigureCommand(CLI::App& app, Action* action);
void AddViewCommand(CLI::App& app, Action* action);
void AddBenchCommand(CLI::App& app, Action* action);
void AddRunCommand(CLI::App& app, Action* action);

}  // namespace airhunt::app
