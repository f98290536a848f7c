#pragma once
/// @file
/// 3D position of a detected object from its mask and the frame's depth (paper §IV-A, after
/// ConceptGraphs): every mask pixel with depth is unprojected into the world and the position is
/// the per-axis median of those points, which ignores background pixels that leak into the mask
/// at the object's border.

#include <string>

#include "airhunt/core/geometry.hpp"
#include "airhunt/core/options.hpp"
#include "airhunt/core/status.hpp"
#include "airhunt/perception/camera_frame.hpp"
#include "airhunt/perception/detection.hpp"

namespace airhunt::perception {

struct ObjectPositionOptions {
  /// Fewer mask pixels with depth than this give no position (a few pixels are mostly border).
  int min_points = 3;
  /// Pixels deeper than this are ignored [m] (depth there is too coarse to place an object).
  double max_depth_m = 150.0;

  [[nodiscard]] std::string Validate() const;
};
void VisitFields(FieldVisitor& v, ObjectPositionOptions& o);

struct ObjectPosition {
  Vec3d p_W = Vec3d::Zero();  ///< per-axis median of the unprojected mask points
  int points_used = 0;        ///< mask pixels with usable depth
  double spread_m = 0.0;      ///< median distance of those points from p_W (a size/quality cue)
  double range_m = 0.0;       ///< distance from the camera centre to p_W
};

/// kInvalidArgument when the detection's mask indexes outside the frame; kNotFound when fewer
/// than min_points mask pixels have usable depth.
[[nodiscard]] Result<ObjectPosition> EstimateObjectPosition(const Detection& detection, const CameraFrame& frame,
                                                            const ObjectPositionOptions& options);

}  // namespace airhunt::perception
