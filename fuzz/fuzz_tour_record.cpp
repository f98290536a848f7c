// Tour records (`airhunt sop tours FILE`, written by `run --record-tours`): one JSON line each.
#include "airhunt/planning/tour_record.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const airhunt::Result<airhunt::planning::TourRecord> r =
      airhunt::planning::ParseTourRecord(airhunt::fuzz::AsString(data, size));
  if (r.ok()) (void)airhunt::planning::ParseTourRecord(airhunt::planning::FormatTourRecord(*r));
  return 0;
}
