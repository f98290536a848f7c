#pragma once
/// @file
/// A diagnostic, not a method: Task 1 answered from ground truth. The harness tells this back end
/// where each camera frame was taken (RecordFrame) and where the target is; a Task 1 request is
/// then scored by how squarely each keyframe's camera faces the target, which is the value map a
/// perfect VLM would build. It answers the question the simulated VLM cannot: would SGCP find the
/// target sooner than a geometric tour if its values pointed the right way? Everything else (Task 0,
/// Task 2, latencies, the budget, failures) is the wrapped back end's, so only the values change.
///
/// Config `diagnostics.oracle_value` (off). Runs flown with it count their oracle answers in
/// value_signal.oracle_value_answers, and the bench report flags them GROUND TRUTH; never compare
/// them with methods as if they were one.

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "airhunt/core/geometry.hpp"
#include "airhunt/core/options.hpp"
#include "airhunt/reasoning/vlm_backend.hpp"

namespace airhunt::harness {

/// YAML `diagnostics`: ground-truth instruments for diagnosing the search. Off by default.
struct DiagnosticsOptions {
  /// Task 1 scores from the target's true bearing (OracleValueVlm), an upper bound on the value
  /// signal. Ground truth: never on in a method comparison.
  bool oracle_value = false;
  /// Oracle score of a keyframe: floor + (ceiling - floor) * ((1 + cos a) / 2)^exponent,
  /// a = the horizontal angle between the camera's optical axis and its bearing to the target.
  double oracle_value_exponent = 2.0;
  double oracle_value_floor = 0.05;
  double oracle_value_ceiling = 0.95;
  [[nodiscard]] std::string Validate() const;
};
void VisitFields(FieldVisitor& v, DiagnosticsOptions& o);

/// The oracle score of a camera at `X_WC` (optical axis = its z axis) for a target at `target_W`.
[[nodiscard]] double OracleScore(const DiagnosticsOptions& options, const Iso3d& X_WC, const Vec3d& target_W);

class OracleValueVlm final : public reasoning::VlmBackend {
 public:
  OracleValueVlm(std::unique_ptr<reasoning::VlmBackend> inner, DiagnosticsOptions options, Vec3d target_W);

  [[nodiscard]] std::string Name() const override { return "oracle-value(" + inner_->Name() + ")"; }
  [[nodiscard]] bool IsBlocking() const override { return inner_->IsBlocking(); }

  /// Remembers where the camera was when it took `rgb` at `stamp_s` (the harness calls it for
  /// every rendered frame; keyframes are found again by stamp and image).
  void RecordFrame(double stamp_s, const std::vector<std::uint8_t>& rgb, const Iso3d& X_WC);

  /// Task 1: the inner back end's reply (latency, usage, failures), its values replaced by the
  /// oracle's when it succeeded. A keyframe that was never recorded makes the reply a kInternal
  /// error naming it (a harness bug, not something to answer around). Other tasks: the inner's.
  reasoning::BackendReply Answer(const reasoning::VlmRequest& request, double send_time_s,
                                 std::stop_token stop) override;

  /// Task 1 requests answered by the oracle so far.
  [[nodiscard]] int answered() const;

 private:
  struct Recorded {
    std::uint64_t rgb_hash = 0;
    Iso3d X_WC = Iso3d::Identity();
  };
  std::unique_ptr<reasoning::VlmBackend> inner_;
  DiagnosticsOptions options_;
  Vec3d target_W_;
  mutable std::mutex mutex_;
  std::multimap<double, Recorded> frames_;  // by stamp
  int answered_ = 0;
};

}  // namespace airhunt::harness
