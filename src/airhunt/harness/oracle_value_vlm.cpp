#include "airhunt/harness/oracle_value_vlm.hpp"

#include <algorithm>
#include <cmath>
#include <string_view>
#include <variant>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "airhunt/core/rng.hpp"

namespace airhunt::harness {
namespace {

// The frames of one stamp (the three cameras) differ in content: FNV-1a over the image bytes.
std::uint64_t HashImage(const std::vector<std::uint8_t>& rgb) {
  return HashName(std::string_view(reinterpret_cast<const char*>(rgb.data()), rgb.size()));
}

}  // namespace

std::string DiagnosticsOptions::Validate() const {
  if (!(oracle_value_exponent > 0.0 && oracle_value_exponent <= 100.0)) {
    return FieldError("oracle_value_exponent", oracle_value_exponent, "must be in (0, 100]");
  }
  if (std::string w = ProbabilityError("oracle_value_floor", oracle_value_floor); !w.empty()) return w;
  if (!(oracle_value_ceiling > oracle_value_floor && oracle_value_ceiling <= 1.0)) {
    return FieldError("oracle_value_ceiling", oracle_value_ceiling,
                      fmt::format("must be in (oracle_value_floor = {}, 1]", oracle_value_floor));
  }
  return "";
}

void VisitFields(FieldVisitor& v, DiagnosticsOptions& o) {
  v.Field("oracle_value", &o.oracle_value,
          "GROUND TRUTH, a diagnostic, never a method: Task 1 scored by how squarely each keyframe's camera faces "
          "the target (the value map of a perfect VLM; harness/oracle_value_vlm.hpp)");
  v.Field("oracle_value_exponent", &o.oracle_value_exponent,
          "oracle score = floor + (ceiling - floor) * ((1 + cos a) / 2)^exponent, a = camera axis to target bearing");
  v.Field("oracle_value_floor", &o.oracle_value_floor, "oracle score of a camera facing away from the target");
  v.Field("oracle_value_ceiling", &o.oracle_value_ceiling, "oracle score of a camera facing the target");
}

double OracleScore(const DiagnosticsOptions& options, const Iso3d& X_WC, const Vec3d& target_W) {
  const Vec3d axis = X_WC.linear().col(2);
  const Vec3d to_target = target_W - X_WC.translation();
  const double axis_norm = std::hypot(axis.x(), axis.y());
  const double target_norm = std::hypot(to_target.x(), to_target.y());
  // Straight up or down, or standing on the target: no bearing, the middle score.
  const double cos_a = axis_norm > 1e-9 && target_norm > 1e-9
                           ? (axis.x() * to_target.x() + axis.y() * to_target.y()) / (axis_norm * target_norm)
                           : 0.0;
  const double facing = std::pow(0.5 * (1.0 + std::clamp(cos_a, -1.0, 1.0)), options.oracle_value_exponent);
  return options.oracle_value_floor + (options.oracle_value_ceiling - options.oracle_value_floor) * facing;
}

OracleValueVlm::OracleValueVlm(std::unique_ptr<reasoning::VlmBackend> inner, DiagnosticsOptions options, Vec3d target_W)
    : inner_(std::move(inner)), options_(options), target_W_(target_W) {}

void OracleValueVlm::RecordFrame(double stamp_s, const std::vector<std::uint8_t>& rgb, const Iso3d& X_WC) {
  const std::scoped_lock lock(mutex_);
  frames_.emplace(stamp_s, Recorded{HashImage(rgb), X_WC});
}

int OracleValueVlm::answered() const {
  const std::scoped_lock lock(mutex_);
  return answered_;
}

reasoning::BackendReply OracleValueVlm::Answer(const reasoning::VlmRequest& request, double send_time_s,
                                               std::stop_token stop) {
  // The inner back end answers every request, Task 1 too, so its latencies and random draws are
  // those of a run without the oracle; only the Task 1 text is replaced.
  reasoning::BackendReply reply = inner_->Answer(request, send_time_s, stop);
  const auto* task1 = std::get_if<reasoning::Task1Request>(&request);
  if (task1 == nullptr || !reply.status.ok()) return reply;
  nlohmann::json values = nlohmann::json::array();
  const std::scoped_lock lock(mutex_);
  for (std::size_t i = 0; i < task1->keyframes.size(); ++i) {
    const reasoning::Keyframe& k = task1->keyframes[i];
    const std::uint64_t hash = HashImage(k.image.rgb);
    const Recorded* found = nullptr;
    for (auto [it, end] = frames_.equal_range(k.stamp_s); it != end && found == nullptr; ++it) {
      if (it->second.rgb_hash == hash) found = &it->second;
    }
    if (found == nullptr) {
      reply.status = Internal(fmt::format("oracle-value: keyframes[{}] (id {}, t = {} s) was never recorded", i, k.id,
                                          k.stamp_s));
      return reply;
    }
    const double score = OracleScore(options_, found->X_WC, target_W_);
    values.push_back({{"image", i + 1}, {"value", std::round(score * 1000.0) / 1000.0}});
  }
  reply.raw_text = nlohmann::json{{"values", values}}.dump();
  ++answered_;
  return reply;
}

}  // namespace airhunt::harness
