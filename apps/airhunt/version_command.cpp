#include <iostream>

#include "airhunt/core/version.hpp"
#include "command.hpp"

namespace airhunt::app {

void AddVersionCommand(CLI::App& app, Action* action) {
  CLI::App* cmd = app.add_subcommand("version", "Print the version and the git commit it was built from");
  cmd->callback([action] {
    *action = [] {
      std::cout << "airhunt " << kVersion << " (" << kGitSha << ")\n";
      return kExitOk;
    };
  });
}

}  // namespace airhunt::app
