#include "airhunt/mission/world_model.hpp"

#include <stdexcept>

namespace airhunt::mission {

namespace {

const WorldModelOptions& Validated(const WorldModelOptions& options) {
  if (const std::string why = options.Validate(); !why.empty()) throw std::invalid_argument("WorldModelOptions: " + why);
  return options;
}

}  // namespace

std::string WorldModelOptions::Validate() const {
  if (std::string w = occupancy.Validate(); !w.empty()) return "occupancy." + w;
  if (std::string w = frontiers.Validate(); !w.empty()) return "frontiers." + w;
  if (std::string w = esdf.Validate(); !w.empty()) return "esdf." + w;
  if (std::string w = value.Validate(); !w.empty()) return "value." + w;
  return "";
}

WorldModel::WorldModel(const WorldModelOptions& options)
    : occupancy_(Validated(options).occupancy),
      frontiers_(options.frontiers),
      esdf_(options.esdf),
      values_(options.value, occupancy_.resolution_m()) {}

WorldModelUpdate WorldModel::Integrate(const map::Scan& scan, const Vec3d& esdf_centre_W, const Clock* timing_clock) {
  WorldModelUpdate out;
  const auto fail = [&](const char* stage, const Status& status) {
    out.status = status;
    out.failed_stage = stage;
    if (status_.ok()) status_ = status.WithContext(std::string("world model: ") + stage);
    return out;
  };
  if (const map::ScanIntegrationResult r = map::IntegrateScan(scan, &occupancy_); !r.status.ok()) {
    return fail("occupancy", r.status);
  }
  const map::FrontierUpdateResult fr = frontiers_.Update(occupancy_, timing_clock);
  out.frontier_duration_s = fr.duration_s;
  if (!fr.status.ok()) return fail("frontiers", fr.status);
  if (const map::EsdfUpdateResult er = esdf_.Update(occupancy_, esdf_centre_W); !er.status.ok()) {
    return fail("esdf", er.status);
  }
  return out;
}

}  // namespace airhunt::mission
