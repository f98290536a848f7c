// TSPLIB .sop files (`airhunt sop solve`, the benchmark's instances).
#include "airhunt/sop/tsplib.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace sop = airhunt::sop;
  const airhunt::Result<sop::SopProblem> p = sop::ParseSop(airhunt::fuzz::AsString(data, size), "fuzz.sop");
  // A parsed problem writes back and parses again; WriteSop requires a feasible one (a cyclic
  // precedence has no closure: it throws by contract).
  if (p.ok() && p->IsFeasible()) (void)sop::ParseSop(sop::WriteSop(*p), "fuzz-rewritten.sop");
  return 0;
}
