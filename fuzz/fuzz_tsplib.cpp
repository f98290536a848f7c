// TSPLIB .sop files (`airhunt sop solve`, the benchmark's instances).
#include "airhunt/sop/tsplib.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const airhunt::Result<airhunt::sop::SopProblem> p = airhunt::sop::ParseSop(airhunt::fuzz::AsString(data, size), "fuzz.sop");
  // A parsed problem writes back and parses again.
  if (p.ok()) (void)airhunt::sop::ParseSop(airhunt::sop::WriteSop(*p), "fuzz-rewritten.sop");
  return 0;
}
