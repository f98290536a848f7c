#pragma once
/// @file
/// Camera frames for the replay: a simulated camera image encoded as JPEG (or PNG).

#include "airhunt/core/status.hpp"
#include "airhunt/replay/records.hpp"
#include "airhunt/reasoning/vlm_types.hpp"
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

/// Camera centre and heading of its optical axis (the camera's z axis, OpenCV convention).
[[nodiscard]] PoseYaw CameraPoseOf(const Iso3d& X_WC);

/// Encodes a VLM request's image (reasoning::Image: pixels only) into a record's format, width,
/// height and bytes; the caller fills in time, camera and pose. Errors as above.
[[nodiscard]] Result<FrameRecord> EncodeFrameImage(const reasoning::Image& image, const FrameOptions& options,
                                                   const std::string& note = "");

}  // namespace airhunt::replay
