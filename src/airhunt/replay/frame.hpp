#pragma once
/// @file
/// Camera frames for the replay: a simulated camera image encoded as JPEG (or PNG).

#include "airhunt/core/status.hpp"
#include "airhunt/replay/records.hpp"
#include "airhunt/sim/camera.hpp"

namespace airhunt::replay {

struct FrameOptions {
  /// JPEG quality; 80 keeps a 160x92 frame near 4 kB.
  int jpeg_quality = 80;
  bool png = false;  ///< lossless instead of JPEG
  [[nodiscard]] std::string Validate() const;
};
void VisitFields(FieldVisitor& v, FrameOptions& o);

/// Encodes `image` (its rgb channel). Errors: kInvalidArgument for invalid options or an image
/// whose rgb size does not match width x height.
[[nodiscard]] Result<FrameRecord> MakeFrameRecord(const sim::CameraImage& image, const FrameOptions& options,
                                                  const std::string& note = "");

}  // namespace airhunt::replay
