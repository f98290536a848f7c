// The `airhunt` command line. Sub-commands live one per file (see command.hpp).
#include <CLI/CLI.hpp>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <iostream>

#include "airhunt/core/data_path.hpp"
#include "airhunt/core/logging.hpp"
#include "airhunt/core/text.hpp"
#include "command.hpp"

namespace airhunt::app {

int ExitCodeFor(const Status& status) {
  switch (status.code()) {
    case StatusCode::kOk: return kExitOk;
    case StatusCode::kInvalidArgument:
    case StatusCode::kParseError:
    case StatusCode::kNotFound: return kExitBadInput;
    default: return kExitFailure;
  }
}

const CLI::Validator& SeedCheck() {
  static const CLI::Validator check(
      [](std::string& text) -> std::string {
        const std::string max = "18446744073709551615";  // 2^64 - 1
        const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
        const std::size_t first = text.find_first_not_of('0');
        const std::string significant = first == std::string::npos ? "0" : text.substr(first);
        const bool fits = significant.size() < max.size() || (significant.size() == max.size() && significant <= max);
        if (digits && fits) {
          text = significant;  // CLI11 converts with strtoull in base 0: "010" would be octal 8
          return "";
        }
        return "'" + text + "' is not a seed: it must be an integer in [0, 2^64 - 1] written in decimal digits";
      },
      "SEED");
  return check;
}

const CLI::Validator& TextCheck() {
  static const CLI::Validator check(
      [](const std::string& text) -> std::string {
        const std::string why = airhunt::Utf8Error(text);
        return why.empty() ? "" : "'" + airhunt::RepairUtf8(text) + "' is not UTF-8 text: " + why;
      },
      "TEXT");
  return check;
}

namespace {

// Flushes stdout (C and C++ streams): kIoError when a write behind it failed.
Status FlushStandardOutput() {
  errno = 0;
  std::cout.flush();
  const bool cpp_ok = static_cast<bool>(std::cout);
  const bool c_ok = std::fflush(stdout) == 0 && std::ferror(stdout) == 0;
  if (cpp_ok && c_ok) return Status::Ok();
  const char* why = errno != 0 ? std::strerror(errno) : "write failed";
  return IoError(std::string("cannot write to standard output: ") + why);
}

}  // namespace

int ReportError(const Status& status) {
  std::fprintf(stderr, "airhunt: %s\n", status.ToString().c_str());
  return ExitCodeFor(status);
}

}  // namespace airhunt::app

int main(int argc, char** argv) {
  using namespace airhunt::app;
  CLI::App app{"AirHunt: find an object described in plain language with a drone, in simulation or for real.\n"
               "Run `airhunt help` for the list of commands, `airhunt COMMAND --help` for one."};
  app.set_help_flag("-h,--help", "Print this help and exit");
  app.require_subcommand(0, 1);
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error or off (logs go to stderr)")
      ->capture_default_str();
  std::string data_dir;
  app.add_option("--data-dir", data_dir,
                 "folder holding prompts/ and affinity/ (default: $AIRHUNT_DATA, else PREFIX/share/airhunt beside "
                 "the binary, else the source tree's data/)");

  Action action;
  CLI::App* help = app.add_subcommand("help", "Print the list of commands");
  help->callback([&] {
    action = [&] {
      // app.help() would describe the chosen sub-command (`help` itself); format the top level.
      std::cout << app.get_formatter()->make_help(&app, "airhunt", CLI::AppFormatMode::Normal);
      return kExitOk;
    };
  });
  AddVersionCommand(app, &action);
  AddSopCommand(app, &action);
  AddDemoCommand(app, &action);
  AddWorldCommand(app, &action);
  AddVlmCommand(app, &action);
  AddFigureCommand(app, &action);
  AddViewCommand(app, &action);
  AddBenchCommand(app, &action);
  AddRunCommand(app, &action);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }
  if (const airhunt::Status s = airhunt::SetupLogging(log_level); !s.ok()) return ReportError(s);
  if (data_dir.empty()) {
    if (const char* env = std::getenv("AIRHUNT_DATA"); env != nullptr) data_dir = env;
  }
  if (!data_dir.empty()) airhunt::SetDataDirectory(data_dir);
  int code = kExitOk;
  if (!action) {
    std::cout << app.help();
  } else {
    try {
      code = action();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "airhunt: unexpected error: %s\n", e.what());
      code = kExitFailure;
    }
  }
  // Results go to stdout: a full disk or a closed pipe behind `> file` is a failed run (exit 1),
  // not a silent success.
  if (const airhunt::Status s = FlushStandardOutput(); !s.ok()) {
    ReportError(s);
    return code == kExitOk ? kExitFailure : code;
  }
  return code;
}
