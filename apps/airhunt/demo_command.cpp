// Placeholder until the SOP module lands (replaced in the same session).
#include "command.hpp"
namespace airhunt::app {
void AddDemoCommand(CLI::App&, Action*) {}
}  // namespace airhunt::app
