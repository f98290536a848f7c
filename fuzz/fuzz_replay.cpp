// Replay records (`airhunt view|figure FILE`): the decompressed JSON lines, read strictly and
// with allow_truncated.
#include "airhunt/replay/reader.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = airhunt::fuzz::AsString(data, size);
  airhunt::replay::ReadOptions options;
  options.max_record_bytes = 1 << 16;
  (void)airhunt::replay::ParseReplayText(text, "fuzz.replay", options);
  options.allow_truncated = true;
  (void)airhunt::replay::ParseReplayText(text, "fuzz.replay", options);
  return 0;
}
