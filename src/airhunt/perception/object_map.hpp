#pragma once
/// @file
/// The 3D object map (paper §IV-A, the O(I_j) of task-aware keyframes): detections from every
/// frame are placed in the world (object_position.hpp) and fused with earlier detections of the
/// same object. Association is greedy per frame, highest score first: a detection joins the
/// nearest object of the same category within `association_distance_m` that no other detection
/// of the same frame has taken; otherwise it starts a new object. Object ids are stable (1, 2,
/// 3, ... in creation order) and never reused.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "airhunt/core/geometry.hpp"
#include "airhunt/core/options.hpp"
#include "airhunt/core/status.hpp"
#include "airhunt/perception/camera_frame.hpp"
#include "airhunt/perception/detection.hpp"
#include "airhunt/perception/object_position.hpp"

namespace airhunt::perception {

struct ObjectMapOptions {
  /// A detection farther than this from every object of its category starts a new object [m].
  /// 3 m: larger than the position error of a 0.5 m object seen from 30 m (depth quantisation and
  /// mask leakage, ~1 m), smaller than the spacing of parked cars (~5 m).
  double association_distance_m = 3.0;
  /// Detections below this score are not integrated.
  double min_score = 0.0;
  /// Most keyframe ids kept per object (the oldest are dropped first).
  int max_keyframes_per_object = 32;
  ObjectPositionOptions position;

  [[nodiscard]] std::string Validate() const;
};
void VisitFields(FieldVisitor& v, ObjectMapOptions& o);

/// One fused object.
struct MapObject {
  std::int64_t id = 0;
  std::string category;
  /// Score-weighted mean of the detections' positions.
  Vec3d p_W = Vec3d::Zero();
  double score = 0.0;       ///< mean detection score
  double max_score = 0.0;   ///< best detection score
  int observations = 0;     ///< detections fused into it
  double first_seen_s = 0.0;
  double last_seen_s = 0.0;
  std::vector<std::uint64_t> keyframe_ids;  ///< frames that saw it, oldest first, no repeats
  double weight = 0.0;      ///< sum of the fused scores (the position's weight)
  /// Extent in the world: the score-weighted mean (weights as for p_W) of each detection's box
  /// of its unprojected mask points, kExtentQuantile to 1 - kExtentQuantile per axis, so the
  /// background pixels that leak into a mask's border do not inflate it. Only the surfaces the
  /// cameras saw count, so an object seen from one side is thin along the view. Grown to
  /// contain p_W.
  Aabb bounds_W{Vec3d::Zero(), Vec3d::Zero()};
  double extent_weight = 0.0;  ///< sum of the scores of the detections that gave an extent
};

/// Lower per-axis quantile of a detection's points that bounds its extent (MapObject::bounds_W).
/// 0.1: a mask's border leakage is measured at a few percent of its pixels; not an option so
/// that the mission config (and its hash) stay as they are.
inline constexpr double kExtentQuantile = 0.1;

/// What one Integrate() call did. object_ids[i] belongs to detections[i]: the object it joined or
/// started, or 0 when it was not integrated (score below min_score, no usable depth).
struct IntegrateResult {
  std::vector<std::int64_t> object_ids;
  int created = 0;
  int merged = 0;
  int skipped = 0;
};

class ObjectMap {
 public:
  /// Throws std::invalid_argument when options.Validate() fails.
  explicit ObjectMap(ObjectMapOptions options = {});

  /// Places and fuses the detections of one frame. `keyframe_id` is the caller's id for the frame
  /// (recorded on every object the frame saw). Detections whose mask does not fit the frame are
  /// skipped (counted in `skipped`).
  IntegrateResult Integrate(std::span<const Detection> detections, const CameraFrame& frame, std::uint64_t keyframe_id);

  /// Every object, in id order.
  [[nodiscard]] const std::vector<MapObject>& objects() const { return objects_; }
  /// The object with this id, or nullptr.
  [[nodiscard]] const MapObject* Find(std::int64_t id) const;
  /// Objects of one category, in id order.
  [[nodiscard]] std::vector<const MapObject*> OfCategory(const std::string& category) const;
  [[nodiscard]] std::size_t size() const { return objects_.size(); }
  [[nodiscard]] const ObjectMapOptions& options() const { return options_; }

 private:
  ObjectMapOptions options_;
  std::vector<MapObject> objects_;  // ids are index + 1
};

}  // namespace airhunt::perception
