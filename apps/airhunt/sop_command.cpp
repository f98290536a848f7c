// Placeholder until the SOP module lands (replaced in the same session).
#include "command.hpp"
namespace airhunt::app {
void AddSopCommand(CLI::App&, Action*) {}
}  // namespace airhunt::app
