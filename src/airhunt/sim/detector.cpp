#include "airhunt/sim/detector.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include <fmt/format.h>

#include "airhunt/core/options.hpp"
#include "airhunt/world/catalog.hpp"

namespace airhunt::sim {
namespace {

double Ramp(double x, double zero_at, double one_at) {
  if (one_at == zero_at) return x >= one_at ? 1.0 : 0.0;
  return std::clamp((x - zero_at) / (one_at - zero_at), 0.0, 1.0);
}

bool Requested(const std::vector<int>& requested, int category) {
  return std::find(requested.begin(), requested.end(), category) != requested.end();
}

}  // namespace

perception::CameraFrame ToCameraFrame(const CameraImage& image) {
  perception::CameraFrame frame;
  frame.camera = image.name;
  frame.t_s = image.t_s;
  frame.intrinsics.width = image.intrinsics.width;
  frame.intrinsics.height = image.intrinsics.height;
  frame.intrinsics.fx = image.intrinsics.fx;
  frame.intrinsics.fy = image.intrinsics.fy;
  frame.intrinsics.cx = image.intrinsics.cx;
  frame.intrinsics.cy = image.intrinsics.cy;
  frame.X_WC = image.X_WC;
  frame.depth_m = image.depth_m;
  frame.rgb = image.rgb;
  perception::FrameLabels labels;
  labels.class_ids.assign(image.class_id.begin(), image.class_id.end());
  labels.instance_ids = image.instance_id;
  frame.labels = std::move(labels);
  return frame;
}

std::string SimulatedDetectorOptions::Validate() const {
  for (auto [name, p] : {std::pair{"max_detection_probability", max_detection_probability},
                         std::pair{"min_visible_fraction", min_visible_fraction},
                         std::pair{"full_visible_fraction", full_visible_fraction}, std::pair{"base_score", base_score},
                         std::pair{"min_score", min_score}, std::pair{"lookalike_rate", lookalike_rate},
                         std::pair{"surface_confusion_rate", surface_confusion_rate},
                         std::pair{"hallucination_rate", hallucination_rate},
                         std::pair{"false_positive_score", false_positive_score}}) {
    if (std::string why = ProbabilityError(name, p); !why.empty()) return why;
  }
  if (!(full_range_m > 0.0)) return fmt::format("full_range_m = {}: must be > 0", full_range_m);
  if (!(max_range_m > full_range_m)) {
    return fmt::format("max_range_m = {}: must be > full_range_m = {}", max_range_m, full_range_m);
  }
  if (min_pixels < 1) return fmt::format("min_pixels = {}: must be >= 1", min_pixels);
  if (full_pixels < min_pixels) return fmt::format("full_pixels = {}: must be >= min_pixels = {}", full_pixels, min_pixels);
  if (reference_width_px < 0) return fmt::format("reference_width_px = {}: must be >= 0 (0 = the frame's width)", reference_width_px);
  if (full_visible_fraction < min_visible_fraction) {
    return fmt::format("full_visible_fraction = {}: must be >= min_visible_fraction = {}", full_visible_fraction,
                       min_visible_fraction);
  }
  if (!(score_noise_stddev >= 0.0) || !std::isfinite(score_noise_stddev)) {
    return fmt::format("score_noise_stddev = {}: must be finite and >= 0", score_noise_stddev);
  }
  return "";
}

void VisitFields(FieldVisitor& v, SimulatedDetectorOptions& o) {
  v.Field("max_detection_probability", &o.max_detection_probability, "detection probability in the best case");
  v.Field("full_range_m", &o.full_range_m, "range up to which distance does not lower the probability [m]");
  v.Field("max_range_m", &o.max_range_m, "range at which the probability reaches 0 [m]");
  v.Field("min_pixels", &o.min_pixels, "instances with fewer pixels are never detected");
  v.Field("full_pixels", &o.full_pixels, "instances with this many pixels are not penalised for size");
  v.Field("reference_width_px", &o.reference_width_px,
          "camera width [px] the pixel thresholds refer to; frame pixel counts are scaled by (this / width)^2 (0 = no scaling)");
  v.Field("min_visible_fraction", &o.min_visible_fraction, "visible fraction below which nothing is detected");
  v.Field("full_visible_fraction", &o.full_visible_fraction, "visible fraction from which occlusion does not matter");
  v.Field("base_score", &o.base_score, "score of a best-case detection before noise");
  v.Field("score_noise_stddev", &o.score_noise_stddev, "Gaussian noise on every score");
  v.Field("min_score", &o.min_score, "scores are clamped to [min_score, 1]");
  v.Field("lookalike_rate", &o.lookalike_rate, "probability a detected object is reported as a look-alike");
  v.Field("surface_confusion_rate", &o.surface_confusion_rate,
          "probability per region of fence / dark patch / stairs that it is reported as its look-alike");
  v.Field("hallucination_rate", &o.hallucination_rate, "probability of one hallucinated detection per frame");
  v.Field("false_positive_score", &o.false_positive_score, "score of confusions and hallucinations before noise");
}

SimulatedDetector::SimulatedDetector(const world::Scene& scene, SimulatedDetectorOptions options, std::uint64_t seed)
    : options_(options), rng_(RngStreams(seed).Stream("sim.detector")) {
  if (std::string why = options_.Validate(); !why.empty()) {
    throw std::invalid_argument("SimulatedDetectorOptions: " + why);
  }
  for (const world::SceneObject& o : scene.objects) {
    if (o.instance_id >= instances_.size()) instances_.resize(o.instance_id + 1);
    instances_[o.instance_id] = InstanceInfo{o.category, o.Center(), o.size_m};
  }
}

double SimulatedDetector::DetectionProbability(double range_m, int pixels, double visible_fraction) const {
  const double g_dist = 1.0 - Ramp(range_m, options_.full_range_m, options_.max_range_m);
  const double g_area = pixels < options_.min_pixels ? 0.0 : Ramp(pixels, options_.min_pixels, options_.full_pixels);
  const double g_vis = Ramp(visible_fraction, options_.min_visible_fraction, options_.full_visible_fraction);
  return options_.max_detection_probability * g_dist * g_area * g_vis;
}

double SimulatedDetector::ProbabilityOf(const InstanceInfo& info, std::size_t pixel_count,
                                        const perception::CameraFrame& frame) const {
  const double fx = frame.intrinsics.fx, fy = frame.intrinsics.fy;
  const Vec3d to_object = info.center_W - frame.X_WC.translation();
  const double range = std::max(to_object.norm(), 1e-3);
  // Unoccluded silhouette of the box: its side seen at the elevation angle plus its top.
  const double sin_elev = std::min(1.0, std::abs(to_object.z()) / range);
  const double cos_elev = std::sqrt(std::max(0.0, 1.0 - sin_elev * sin_elev));
  const double side = 0.5 * (info.size_m.x() + info.size_m.y()) * info.size_m.z();
  const double top = info.size_m.x() * info.size_m.y();
  const double expected_px = std::max(1.0, (side * cos_elev + top * sin_elev) * fx * fy / (range * range));
  const double visible = std::min(1.0, static_cast<double>(pixel_count) / expected_px);
  // Pixels of this frame -> pixels of the reference camera (see reference_width_px).
  const double px_scale = options_.reference_width_px > 0
                              ? std::pow(static_cast<double>(options_.reference_width_px) / frame.width(), 2)
                              : 1.0;
  const int reference_pixels = static_cast<int>(std::min(1e9, std::round(static_cast<double>(pixel_count) * px_scale)));
  return DetectionProbability(range, reference_pixels, visible);
}

double SimulatedDetector::InstanceProbability(const perception::CameraFrame& frame, std::uint32_t instance) const {
  if (!frame.labels || instance == 0 || instance >= instances_.size() || instances_[instance].category < 0) return 0.0;
  const auto& ids = frame.labels->instance_ids;
  const auto pixels = static_cast<std::size_t>(std::count(ids.begin(), ids.end(), instance));
  return pixels == 0 ? 0.0 : ProbabilityOf(instances_[instance], pixels, frame);
}

Result<std::vector<perception::Detection>> SimulatedDetector::Detect(const perception::CameraFrame& frame,
                                                                      std::span<const std::string> categories) {
  return DetectWithInstances(frame, categories, nullptr);
}

Result<std::vector<perception::Detection>> SimulatedDetector::DetectWithInstances(
    const perception::CameraFrame& frame, std::span<const std::string> categories,
    std::vector<std::uint32_t>* instance_ids) {
  if (instance_ids != nullptr) instance_ids->clear();
  if (std::string why = frame.Validate(); !why.empty()) {
    return InvalidArgument(fmt::format("frame '{}' at t = {} s: {}", frame.camera, frame.t_s, why));
  }
  if (!frame.labels) {
    return InvalidArgument(fmt::format("frame '{}' at t = {} s: the simulated detector needs class/instance labels",
                                       frame.camera, frame.t_s));
  }
  std::vector<int> requested;
  if (categories.empty()) {
    for (int c = 0; c < world::CategoryCount(); ++c) requested.push_back(c);
  } else {
    for (const std::string& name : categories) {
      if (std::optional<int> c = world::CategoryFromName(name)) requested.push_back(*c);
      // An open-vocabulary detector asked for a word it has no object for simply finds nothing.
    }
  }
  const perception::FrameLabels& labels = *frame.labels;
  const int width = frame.width();
  const std::size_t n = frame.PixelCount();
  // Pixels of this frame → pixels of the reference camera (see reference_width_px).
  const double px_scale = options_.reference_width_px > 0
                              ? std::pow(static_cast<double>(options_.reference_width_px) / width, 2)
                              : 1.0;
  const auto reference_pixels = [&](std::size_t count) {
    return static_cast<int>(std::min(1e9, std::round(static_cast<double>(count) * px_scale)));
  };

  auto make = [&](std::string category, std::vector<std::uint32_t> mask, double score, std::uint32_t instance) {
    perception::Detection d;
    d.category = std::move(category);
    d.box = perception::BoxOfMask(mask, width);
    d.mask = std::move(mask);
    d.score = std::clamp(score + options_.score_noise_stddev * rng_.Normal(), options_.min_score, 1.0);
    d.camera = frame.camera;
    d.stamp_s = frame.t_s;
    if (instance_ids != nullptr) instance_ids->push_back(instance);
    return d;
  };

  std::vector<perception::Detection> out;

  // Objects, in instance-id order so the random draws do not depend on hash order.
  std::map<std::uint32_t, std::vector<std::uint32_t>> pixels_of;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t id = labels.instance_ids[i];
    if (id != 0 && id < instances_.size() && instances_[id].category >= 0) {
      pixels_of[id].push_back(static_cast<std::uint32_t>(i));
    }
  }
  for (auto& [id, mask] : pixels_of) {
    const InstanceInfo& info = instances_[id];
    const double p = ProbabilityOf(info, mask.size(), frame);
    if (!rng_.Bernoulli(p)) continue;
    const double quality = p / options_.max_detection_probability;
    int reported = info.category;
    double score = options_.base_score * (0.5 + 0.5 * quality);
    if (rng_.Bernoulli(options_.lookalike_rate)) {
      std::vector<int> lookalikes;
      for (std::string_view other : world::CategoryInfoOf(info.category).confusable_with) {
        if (std::optional<int> c = world::CategoryFromName(other)) lookalikes.push_back(*c);
      }
      if (!lookalikes.empty()) {
        reported = lookalikes[static_cast<std::size_t>(rng_.UniformInt(0, static_cast<std::int64_t>(lookalikes.size()) - 1))];
        score = options_.false_positive_score * (0.5 + 0.5 * quality);
      }
    }
    if (!Requested(requested, reported)) continue;
    out.push_back(make(std::string(world::CategoryInfoOf(reported).name), std::move(mask), score, id));
  }

  // Surface look-alikes: one trial per 4-connected region of a confusable surface class.
  std::vector<std::uint8_t> seen(n, 0);
  std::vector<std::uint32_t> stack;
  for (std::size_t start = 0; start < n; ++start) {
    const std::uint32_t cls = labels.class_ids[start];
    // Only surface classes (below kSurfaceClassCount; object labels start at 64) can be look-alikes.
    if (seen[start] || cls == 0 || cls >= static_cast<std::uint32_t>(world::kSurfaceClassCount)) continue;
    const std::string_view lookalike = world::InfoOf(static_cast<world::SurfaceClass>(cls)).confusable_with;
    if (lookalike.empty()) continue;
    std::vector<std::uint32_t> region;
    stack.assign(1, static_cast<std::uint32_t>(start));
    seen[start] = 1;
    while (!stack.empty()) {
      const std::uint32_t i = stack.back();
      stack.pop_back();
      region.push_back(i);
      const int u = static_cast<int>(i % static_cast<std::uint32_t>(width));
      const int v = static_cast<int>(i / static_cast<std::uint32_t>(width));
      const int du[4] = {1, -1, 0, 0}, dv[4] = {0, 0, 1, -1};
      for (int k = 0; k < 4; ++k) {
        const int uu = u + du[k], vv = v + dv[k];
        if (uu < 0 || vv < 0 || uu >= width || vv >= frame.height()) continue;
        const std::size_t j = frame.Index(uu, vv);
        if (seen[j] || labels.class_ids[j] != cls) continue;
        seen[j] = 1;
        stack.push_back(static_cast<std::uint32_t>(j));
      }
    }
    if (reference_pixels(region.size()) < options_.min_pixels) continue;
    if (!rng_.Bernoulli(options_.surface_confusion_rate)) continue;
    const std::optional<int> category = world::CategoryFromName(lookalike);
    if (!category || !Requested(requested, *category)) continue;
    std::sort(region.begin(), region.end());
    out.push_back(make(std::string(lookalike), std::move(region), options_.false_positive_score, 0));
  }

  // Hallucination: a box of a requested category over ground pixels that have depth.
  if (!requested.empty() && rng_.Bernoulli(options_.hallucination_rate)) {
    const int category = requested[static_cast<std::size_t>(rng_.UniformInt(0, static_cast<std::int64_t>(requested.size()) - 1))];
    const int half = static_cast<int>(rng_.UniformInt(2, 7));
    const int cu = static_cast<int>(rng_.UniformInt(0, width - 1));
    const int cv = static_cast<int>(rng_.UniformInt(0, frame.height() - 1));
    std::vector<std::uint32_t> mask;
    for (int v = std::max(0, cv - half); v <= std::min(frame.height() - 1, cv + half); ++v) {
      for (int u = std::max(0, cu - half); u <= std::min(width - 1, cu + half); ++u) {
        if (frame.depth_m[frame.Index(u, v)] > 0.0f) mask.push_back(static_cast<std::uint32_t>(frame.Index(u, v)));
      }
    }
    if (reference_pixels(mask.size()) >= options_.min_pixels) {
      out.push_back(make(std::string(world::CategoryInfoOf(category).name), std::move(mask),
                         options_.false_positive_score, 0));
    }
  }
  return out;
}

}  // namespace airhunt::sim
