#include "airhunt/planning/map_adapters.hpp"

#include <stdexcept>
#include <string>

namespace airhunt::planning {

OccupancyMapView::OccupancyMapView(const map::OccupancyMap& map, double drone_radius_m, const Aabb& bounds_W)
    : map_(&map), drone_radius_m_(drone_radius_m), bounds_W_(bounds_W) {
  if (!(drone_radius_m >= 0.0)) {
    throw std::invalid_argument("OccupancyMapView: drone_radius_m must be >= 0, got " +
                                std::to_string(drone_radius_m));
  }
  if (bounds_W.IsEmpty()) throw std::invalid_argument("OccupancyMapView: bounds_W is empty");
}

bool OccupancyMapView::IsFree(const Vec3d& p_W) const {
  if (!bounds_W_.Contains(p_W)) return false;
  return map_->State(p_W) == map::VoxelState::kFree && map_->IsSafe(p_W, drone_radius_m_, false);
}

bool OccupancyMapView::IsKnown(const Vec3d& p_W) const {
  return map_->State(p_W) != map::VoxelState::kUnknown || !map_->IsSafe(p_W, drone_radius_m_, false);
}

double EsdfDistanceField::Distance(const Vec3d& p_W, Vec3d* gradient) const {
  const map::EsdfSample sample = esdf_->Evaluate(p_W);
  if (gradient != nullptr) *gradient = sample.in_box ? sample.gradient : Vec3d::Zero();
  return sample.distance_m;
}

}  // namespace airhunt::planning
