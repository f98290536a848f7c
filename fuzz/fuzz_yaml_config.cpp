// The mission config (`--config FILE`): YAML onto MissionConfig, then its validation and the
// effective-config dump.
#include "airhunt/core/options.hpp"
#include "airhunt/harness/episode_config.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  airhunt::harness::EpisodeConfig config;
  if (airhunt::LoadOptionsFromYaml(airhunt::fuzz::AsString(data, size), "fuzz.yaml", &config).ok()) {
    (void)config.Validate();
    (void)airhunt::DumpOptionsToYaml(config);
  }
  return 0;
}
