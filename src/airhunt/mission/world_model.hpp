#pragma once
/// @file
/// The planning pathway's maps, updated together: each LiDAR scan goes into the occupancy map,
/// then the frontier tracker and the local ESDF catch up with it, so no reader ever sees a
/// frontier set or a distance field older than the occupancy. The value map (the pathways'
/// meeting point, written by the reasoning pathway) shares the occupancy's resolution. The
/// object map stays with the reasoning pathway, which fuses the detections into it.
///
/// Every stage's status is checked: a scan the map rejects (a non-finite origin, a bad range) or
/// a failed frontier / ESDF update is returned and kept, never dropped; the mission turns it into
/// an event and an ending (Ending::kMapFailure).

#include <string>

#include "airhunt/core/clock.hpp"
#include "airhunt/core/status.hpp"
#include "airhunt/map/esdf.hpp"
#include "airhunt/map/frontier.hpp"
#include "airhunt/map/occupancy_map.hpp"
#include "airhunt/map/scan.hpp"
#include "airhunt/map/value_map.hpp"

namespace airhunt::mission {

struct WorldModelOptions {
  map::OccupancyOptions occupancy;
  map::FrontierOptions frontiers;  ///< its flight volume: where exploration may go
  map::EsdfOptions esdf;
  map::ValueMapOptions value;
  /// "" when valid, else "section.field = value: why".
  [[nodiscard]] std::string Validate() const;
};

/// What one scan did to the maps.
struct WorldModelUpdate {
  Status status;                 ///< the first failed stage's status (ok when all succeeded)
  const char* failed_stage = ""; ///< "occupancy", "frontiers" or "esdf"; "" when ok
  double frontier_duration_s = 0.0;  ///< the frontier tracker's update, on the timing clock (0 without one)
  [[nodiscard]] bool ok() const { return status.ok(); }
};

class WorldModel {
 public:
  /// Throws std::invalid_argument with Validate()'s message when `options` are invalid.
  explicit WorldModel(const WorldModelOptions& options);
  WorldModel(const WorldModel&) = delete;
  WorldModel& operator=(const WorldModel&) = delete;

  /// Integrates `scan`, then updates the frontiers and re-centres the ESDF on `esdf_centre_W`
  /// (the drone). A failed stage stops the update there (later stages would read a map that
  /// did not take the scan). `timing_clock` only times the frontier update (may be null).
  WorldModelUpdate Integrate(const map::Scan& scan, const Vec3d& esdf_centre_W, const Clock* timing_clock);

  /// Ok until an update failed; then that update's status (kept: the maps are suspect from then on).
  [[nodiscard]] const Status& status() const { return status_; }

  [[nodiscard]] const map::OccupancyMap& occupancy() const { return occupancy_; }
  [[nodiscard]] const map::FrontierTracker& frontiers() const { return frontiers_; }
  [[nodiscard]] const map::LocalEsdf& esdf() const { return esdf_; }
  [[nodiscard]] const map::ValueMap& values() const { return values_; }
  /// The value map for its writer, the reasoning pathway.
  [[nodiscard]] map::ValueMap* mutable_values() { return &values_; }

 private:
  map::OccupancyMap occupancy_;
  map::FrontierTracker frontiers_;
  map::LocalEsdf esdf_;
  map::ValueMap values_;
  Status status_;
};

}  // namespace airhunt::mission
