#include "airhunt/sim/simulated_vlm.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "airhunt/core/options.hpp"
#include "airhunt/sim/instruction.hpp"
#include "airhunt/world/catalog.hpp"

namespace airhunt::sim {
namespace {

std::string Where(const std::string& source, const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  if (mark.line < 0) return source;
  return fmt::format("{}:{}", source, mark.line + 1);
}

Result<double> ReadAffinity(const std::string& source, const YAML::Node& node, const std::string& what) {
  double value = 0.0;
  try {
    value = node.as<double>();
  } catch (const YAML::Exception&) {
    return InvalidArgument(fmt::format("{}: {}: '{}' is not a number", Where(source, node), what,
                                       node.IsScalar() ? node.Scalar() : std::string("<not a scalar>")));
  }
  if (!(value >= 0.0 && value <= 1.0)) {
    return InvalidArgument(fmt::format("{}: {}: {} is outside [0, 1]", Where(source, node), what, value));
  }
  return value;
}

struct CategoryCounts {
  std::vector<std::size_t> surface;             // pixels per surface class
  std::size_t surface_total = 0;
  std::map<std::uint32_t, std::size_t> instances;  // object instance -> pixels
  std::map<int, std::size_t> object_classes;       // object category (from the class label) -> pixels
};

CategoryCounts CountLabels(const reasoning::PixelLabels& labels, std::size_t begin_row, std::size_t end_row,
                           std::size_t begin_col, std::size_t end_col, std::size_t width) {
  CategoryCounts c;
  c.surface.assign(world::kSurfaceClassCount, 0);
  for (std::size_t v = begin_row; v < end_row; ++v) {
    for (std::size_t u = begin_col; u < end_col; ++u) {
      const std::size_t i = v * width + u;
      if (i >= labels.class_ids.size()) continue;
      const std::uint32_t cls = labels.class_ids[i];
      if (cls == 0) continue;  // sky
      if (cls < static_cast<std::uint32_t>(world::kSurfaceClassCount)) {
        ++c.surface[cls];
        ++c.surface_total;
      } else if (cls >= world::kObjectLabelBase) {
        const int category = world::CategoryOfLabel(static_cast<world::Label>(std::min<std::uint32_t>(cls, 0xFFFF)));
        if (category >= 0 && category < world::CategoryCount()) ++c.object_classes[category];
      }
      const std::uint32_t instance = i < labels.instance_ids.size() ? labels.instance_ids[i] : 0;
      if (instance != 0 && cls >= world::kObjectLabelBase) ++c.instances[instance];
    }
  }
  return c;
}

// Whether an instance of category `target` covers at least min_object_pixels.
bool TargetCategoryIn(const CategoryCounts& counts, int target, const AppearanceTable& appearance,
                      int min_object_pixels) {
  for (const auto& [instance, pixels] : counts.instances) {
    if (static_cast<int>(pixels) < min_object_pixels) continue;
    auto it = appearance.find(instance);
    if (it != appearance.end() && world::CategoryFromName(it->second.category) == target) return true;
  }
  // Objects with no appearance entry still show their category through the class label.
  for (const auto& [category, pixels] : counts.object_classes) {
    if (category == target && static_cast<int>(pixels) >= min_object_pixels) return true;
  }
  return false;
}


bool IsLookAlike(int a, int b) {
  for (std::string_view name : world::CategoryInfoOf(a).confusable_with) {
    if (!name.empty() && world::CategoryFromName(name) == b) return true;
  }
  for (std::string_view name : world::CategoryInfoOf(b).confusable_with) {
    if (!name.empty() && world::CategoryFromName(name) == a) return true;
  }
  return false;
}

double DrawLatency(const LatencyModel& m, Rng& rng) {
  double latency = rng.Bernoulli(m.tail_probability) ? rng.Uniform(m.tail_min_s, m.tail_max_s)
                                                     : m.median_s * std::exp(m.log_sigma * rng.Normal());
  return std::clamp(latency, 0.05, m.max_s);
}

}  // namespace

AppearanceTable BuildAppearanceTable(const world::Scene& scene) {
  AppearanceTable table;
  for (const world::SceneObject& o : scene.objects) {
    table[o.instance_id] = Appearance{std::string(world::CategoryInfoOf(o.category).name), o.colour, o.type, o.surface};
  }
  return table;
}

double AffinityTable::SurfaceAffinity(int category, world::SurfaceClass surface_class) const {
  const auto c = static_cast<std::size_t>(category);
  const auto s = static_cast<std::size_t>(surface_class);
  if (c >= surface.size() || s >= surface[c].size()) return default_surface_affinity;
  return surface[c][s];
}

Result<AffinityTable> ParseAffinityTable(const std::string& yaml_text, const std::string& source_name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    return ParseError(fmt::format("{}:{}: {}", source_name, e.mark.line + 1, e.msg));
  }
  if (!root.IsMap()) return ParseError(fmt::format("{}: expected a mapping at the top level", source_name));
  AffinityTable table;
  std::vector<bool> covered(static_cast<std::size_t>(world::CategoryCount()), false);
  for (const auto& top : root) {
    const std::string key = top.first.as<std::string>();
    if (key == "default_surface_affinity") {
      Result<double> v = ReadAffinity(source_name, top.second, key);
      if (!v.ok()) return v.status();
      table.default_surface_affinity = *v;
    } else if (key != "categories") {
      return InvalidArgument(fmt::format("{}: unknown key '{}' (expected default_surface_affinity, categories)",
                                         Where(source_name, top.first), key));
    }
  }
  const auto n = static_cast<std::size_t>(world::CategoryCount());
  table.surface.assign(n, std::vector<double>(world::kSurfaceClassCount, table.default_surface_affinity));
  table.related.assign(n, {});
  const YAML::Node categories = root["categories"];
  if (!categories || !categories.IsMap()) {
    return InvalidArgument(fmt::format("{}: missing mapping 'categories'", source_name));
  }
  for (const auto& entry : categories) {
    const std::string name = entry.first.as<std::string>();
    const std::optional<int> category = world::CategoryFromName(name);
    if (!category) {
      return InvalidArgument(fmt::format("{}: unknown category '{}'", Where(source_name, entry.first), name));
    }
    const auto c = static_cast<std::size_t>(*category);
    if (covered[c]) return InvalidArgument(fmt::format("{}: category '{}' listed twice", Where(source_name, entry.first), name));
    covered[c] = true;
    if (!entry.second.IsMap()) {
      return InvalidArgument(fmt::format("{}: category '{}': expected a mapping", Where(source_name, entry.second), name));
    }
    for (const auto& field : entry.second) {
      const std::string fkey = field.first.as<std::string>();
      if (fkey == "surfaces") {
        if (!field.second.IsMap()) {
          return InvalidArgument(fmt::format("{}: {}.surfaces: expected a mapping", Where(source_name, field.second), name));
        }
        for (const auto& s : field.second) {
          const std::string sname = s.first.as<std::string>();
          const std::optional<world::SurfaceClass> cls = world::SurfaceClassFromName(sname);
          if (!cls) {
            return InvalidArgument(fmt::format("{}: {}.surfaces: unknown surface class '{}'", Where(source_name, s.first),
                                               name, sname));
          }
          Result<double> v = ReadAffinity(source_name, s.second, name + ".surfaces." + sname);
          if (!v.ok()) return v.status();
          table.surface[c][static_cast<std::size_t>(*cls)] = *v;
        }
      } else if (fkey == "related") {
        if (!field.second.IsMap()) {
          return InvalidArgument(fmt::format("{}: {}.related: expected a mapping", Where(source_name, field.second), name));
        }
        for (const auto& r : field.second) {
          const std::string rname = r.first.as<std::string>();
          if (!world::CategoryFromName(rname)) {
            return InvalidArgument(fmt::format("{}: {}.related: unknown category '{}'", Where(source_name, r.first), name,
                                               rname));
          }
          Result<double> v = ReadAffinity(source_name, r.second, name + ".related." + rname);
          if (!v.ok()) return v.status();
          table.related[c].emplace_back(rname, *v);
        }
        std::stable_sort(table.related[c].begin(), table.related[c].end(),
                         [](const auto& a, const auto& b) { return a.second > b.second; });
      } else {
        return InvalidArgument(fmt::format("{}: {}: unknown key '{}' (expected surfaces, related)",
                                           Where(source_name, field.first), name, fkey));
      }
    }
  }
  for (std::size_t c = 0; c < n; ++c) {
    if (!covered[c]) {
      return InvalidArgument(fmt::format("{}: category '{}' has no entry (every catalogue category needs one)",
                                         source_name, world::CategoryInfoOf(static_cast<int>(c)).name));
    }
  }
  return table;
}

Result<AffinityTable> LoadAffinityTableFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) return NotFound(fmt::format("affinity table '{}': cannot open the file", path));
  std::stringstream text;
  text << in.rdbuf();
  return ParseAffinityTable(text.str(), path);
}

std::string LatencyModel::Validate() const {
  if (!(median_s > 0.0) || !std::isfinite(median_s)) return fmt::format("median_s = {}: must be finite and > 0", median_s);
  if (!(log_sigma >= 0.0) || !std::isfinite(log_sigma)) return fmt::format("log_sigma = {}: must be finite and >= 0", log_sigma);
  if (std::string why = ProbabilityError("tail_probability", tail_probability); !why.empty()) return why;
  if (!(tail_min_s > 0.0 && tail_max_s >= tail_min_s)) {
    return fmt::format("tail_min_s, tail_max_s = {}, {}: need 0 < tail_min_s <= tail_max_s", tail_min_s, tail_max_s);
  }
  if (!(max_s >= median_s)) return fmt::format("max_s = {}: must be >= median_s = {}", max_s, median_s);
  return "";
}

void VisitFields(FieldVisitor& v, LatencyModel& o) {
  v.Field("median_s", &o.median_s, "median latency of the log-normal body [s]");
  v.Field("log_sigma", &o.log_sigma, "sigma of log(latency)");
  v.Field("tail_probability", &o.tail_probability, "chance of a slow answer");
  v.Field("tail_min_s", &o.tail_min_s, "slow answers are uniform in [tail_min_s, tail_max_s] [s]");
  v.Field("tail_max_s", &o.tail_max_s, "upper end of slow answers [s]");
  v.Field("max_s", &o.max_s, "hard cap on any latency [s]");
}

std::string SimulatedVlmOptions::Validate() const {
  for (auto [name, m] : {std::pair{"task0_latency", &task0_latency}, std::pair{"task1_latency", &task1_latency},
                         std::pair{"task2_latency", &task2_latency}}) {
    if (std::string why = m->Validate(); !why.empty()) return std::string(name) + "." + why;
  }
  for (auto [name, p] : {std::pair{"comparative_weight", comparative_weight}, std::pair{"comparative_low", comparative_low},
                         std::pair{"comparative_high", comparative_high}}) {
    if (std::string why = ProbabilityError(name, p); !why.empty()) return why;
  }
  if (!(comparative_low <= comparative_high)) {
    return fmt::format("comparative_low = {}: must be <= comparative_high = {}", comparative_low, comparative_high);
  }
  if (!(value_noise_stddev >= 0.0) || !std::isfinite(value_noise_stddev)) {
    return fmt::format("value_noise_stddev = {}: must be finite and >= 0", value_noise_stddev);
  }
  for (auto [name, p] : {std::pair{"named_surface_affinity", named_surface_affinity},
                         std::pair{"unnamed_surface_factor", unnamed_surface_factor},
                         std::pair{"related_object_bonus", related_object_bonus},
                         std::pair{"target_in_view_value", target_in_view_value},
                         std::pair{"no_evidence_value", no_evidence_value}, std::pair{"p_correct", p_correct},
                         std::pair{"p_correct_small", p_correct_small},
                         std::pair{"p_confusable_lookalike", p_confusable_lookalike},
                         std::pair{"p_confusable_near_miss", p_confusable_near_miss},
                         std::pair{"p_fooled_small", p_fooled_small}, std::pair{"p_fooled_large", p_fooled_large},
                         std::pair{"p_false_positive", p_false_positive}}) {
    if (std::string why = ProbabilityError(name, p); !why.empty()) return why;
  }
  if (!(reference_width_px >= 1.0) || !std::isfinite(reference_width_px)) {
    return fmt::format("reference_width_px = {}: must be finite and >= 1", reference_width_px);
  }
  if (!(small_apparent_px >= 1.0 && large_apparent_px > small_apparent_px) || !std::isfinite(large_apparent_px)) {
    return fmt::format("small_apparent_px, large_apparent_px = {}, {}: need 1 <= small < large (finite)",
                       small_apparent_px, large_apparent_px);
  }
  if (min_object_pixels < 1) return fmt::format("min_object_pixels = {}: must be >= 1", min_object_pixels);
  if (!(assumed_hfov_deg > 1.0 && assumed_hfov_deg < 179.0)) {
    return fmt::format("assumed_hfov_deg = {}: must be in (1, 179)", assumed_hfov_deg);
  }
  if (!(distance_log_sigma >= 0.0 && distance_log_sigma <= 3.0)) {
    return fmt::format("distance_log_sigma = {}: must be in [0, 3]", distance_log_sigma);
  }
  if (!(named_surface_presence_share >= 0.0 && named_surface_presence_share <= 1.0)) {
    return fmt::format("named_surface_presence_share = {}: must be in [0, 1] (0 = off)", named_surface_presence_share);
  }
  return "";
}

void VisitFields(FieldVisitor& v, SimulatedVlmOptions& o) {
  v.Section("task0_latency", &o.task0_latency, "Task 0 latency model");
  v.Section("task1_latency", &o.task1_latency, "Task 1 latency model");
  v.Section("task2_latency", &o.task2_latency, "Task 2 latency model");
  v.Field("value_noise_stddev", &o.value_noise_stddev, "Task 1: Gaussian noise on every value");
  v.Field("named_surface_affinity", &o.named_surface_affinity, "Task 1: affinity of a surface the instruction names");
  v.Field("unnamed_surface_factor", &o.unnamed_surface_factor,
          "Task 1: other surfaces' affinity is scaled by this when the instruction names surfaces");
  v.Field("related_object_bonus", &o.related_object_bonus, "Task 1: bonus x affinity per related object in view");
  v.Field("target_in_view_value", &o.target_in_view_value, "Task 1: least value of an image showing the target category");
  v.Field("min_object_pixels", &o.min_object_pixels, "instances with fewer pixels go unnoticed");
  v.Field("no_evidence_value", &o.no_evidence_value, "Task 1: value of an image without labels or ground");
  v.Field("named_surface_presence_share", &o.named_surface_presence_share,
          "Task 1: a named surface covering this share of the ground pixels counts as fully present (0 = off)");
  v.Field("comparative_weight", &o.comparative_weight,
          "Task 1: weight of the image's rank in its query (0 = each image scored on its own)");
  v.Field("comparative_low", &o.comparative_low, "Task 1: rank score of the least promising image of a query");
  v.Field("comparative_high", &o.comparative_high, "Task 1: rank score of the most promising image of a query");
  v.Field("reference_width_px", &o.reference_width_px,
          "Task 2: apparent sizes are pixel counts rescaled to an image this wide (same field of view) [px]");
  v.Field("small_apparent_px", &o.small_apparent_px, "Task 2: apparent size of view quality 0 [px]");
  v.Field("large_apparent_px", &o.large_apparent_px, "Task 2: apparent size of view quality 1 [px]");
  v.Field("p_correct", &o.p_correct, "Task 2: probability of picking a present true match seen large");
  v.Field("p_correct_small", &o.p_correct_small, "Task 2: the same, seen small");
  v.Field("p_confusable_lookalike", &o.p_confusable_lookalike,
          "Task 2: share of look-alike instances that confuse the model (drawn once per episode)");
  v.Field("p_confusable_near_miss", &o.p_confusable_near_miss,
          "Task 2: share of colour/type near-miss instances that confuse the model (drawn once per episode)");
  v.Field("p_fooled_small", &o.p_fooled_small, "Task 2: per query, a confusable candidate seen small fools it");
  v.Field("p_fooled_large", &o.p_fooled_large, "Task 2: per query, a confusable candidate seen large fools it");
  v.Field("p_false_positive", &o.p_false_positive, "Task 2: naming an unrelated candidate when nothing matches");
  v.Field("assumed_hfov_deg", &o.assumed_hfov_deg,
          "Task 2 with a distance limit (rec-task2): the camera width the model assumes to judge distance [deg]");
  v.Field("distance_log_sigma", &o.distance_log_sigma,
          "Task 2 with a distance limit (rec-task2): log-normal error of the model's distance judgement");
}

SimulatedVlm::SimulatedVlm(SimulatedVlmOptions options, std::uint64_t seed, AppearanceTable appearance,
                           AffinityTable affinity)
    : options_(std::move(options)), seed_(seed), appearance_(std::move(appearance)), affinity_(std::move(affinity)) {
  if (std::string why = options_.Validate(); !why.empty()) throw std::invalid_argument("SimulatedVlmOptions: " + why);
  if (affinity_.surface.size() != static_cast<std::size_t>(world::CategoryCount()) ||
      affinity_.related.size() != affinity_.surface.size()) {
    throw std::invalid_argument(fmt::format("SimulatedVlm: the affinity table covers {} categories, the catalogue has {}",
                                            affinity_.surface.size(), world::CategoryCount()));
  }
}

double SimulatedVlmOptions::ViewQuality(double pixels, int image_width_px) const {
  if (!(pixels > 0.0) || image_width_px <= 0) return 0.0;
  const double scale = reference_width_px / static_cast<double>(image_width_px);
  const double apparent = pixels * scale * scale;
  const double q = std::log(apparent / small_apparent_px) / std::log(large_apparent_px / small_apparent_px);
  return std::clamp(q, 0.0, 1.0);
}

bool SimulatedVlm::IsConfusable(std::uint64_t key, bool near_miss) const {
  Rng rng = RngStreams(seed_).Stream(near_miss ? "sim.vlm.confusable.near_miss" : "sim.vlm.confusable.lookalike", key);
  return rng.Uniform01() < (near_miss ? options_.p_confusable_near_miss : options_.p_confusable_lookalike);
}

std::string SimulatedVlm::Name() const { return fmt::format("simulated(seed={})", seed_); }

namespace {

struct Judged {
  enum Kind { kMatch, kNearMiss, kLookAlike, kOther } kind = kOther;
  int keyframe = 0;
  std::int64_t id = 0;
  double score = 0.0;
  double quality = 0.0;       // view quality of what the box shows
  double box_height_px = 0.0;
  int image_width_px = 0;
  std::uint64_t key = 0;      // confusability key: the instance id, or the candidate id for surfaces
  std::string shows;  // what the box shows, for the reason text
};

}  // namespace

std::vector<double> ComparativeScores(const std::vector<double>& own, const SimulatedVlmOptions& o,
                                      const std::vector<bool>& shows_target) {
  const std::size_t n = own.size();
  std::vector<double> out = own;
  if (n < 2 || o.comparative_weight == 0.0) return out;
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  const auto shows = [&](std::size_t i) { return i < shows_target.size() && shows_target[i]; };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return shows(a) != shows(b) ? shows(b) : own[a] < own[b];
  });
  const double w = o.comparative_weight;
  double previous = -1.0;
  for (std::size_t r = 0; r < n; ++r) {
    const std::size_t i = order[r];
    const double rank_score = o.comparative_low + (o.comparative_high - o.comparative_low) * static_cast<double>(r) /
                                                      static_cast<double>(n - 1);
    double s = (1.0 - w) * own[i] + w * rank_score;
    // Distinct scores, in rank order: at least 0.01 above the previous rank's.
    s = std::max(s, previous + 0.01);
    out[i] = std::clamp(s, 0.0, 1.0);
    previous = s;
  }
  return out;
}

Result<double> SimulatedVlm::ExpectedValue(const std::string& instruction, const reasoning::Image& image) const {
  Result<ParsedInstruction> parsed = ParseInstruction(instruction);
  if (!parsed.ok()) return parsed.status();
  if (!image.labels || image.width <= 0 || image.height <= 0) return options_.no_evidence_value;
  const CategoryCounts counts = CountLabels(*image.labels, 0, static_cast<std::size_t>(image.height), 0,
                                            static_cast<std::size_t>(image.width), static_cast<std::size_t>(image.width));
  const int target = parsed->category;
  double value = options_.no_evidence_value;
  if (counts.surface_total > 0) {
    value = 0.0;
    double presence = 0.0;
    for (int s = 1; s < world::kSurfaceClassCount; ++s) {
      if (counts.surface[static_cast<std::size_t>(s)] == 0) continue;
      const auto cls = static_cast<world::SurfaceClass>(s);
      double a = affinity_.SurfaceAffinity(target, cls);
      const bool named = std::find(parsed->surroundings.begin(), parsed->surroundings.end(), cls) != parsed->surroundings.end();
      if (!parsed->surroundings.empty()) {
        a = named ? std::max(a, options_.named_surface_affinity) : a * options_.unnamed_surface_factor;
      }
      const double share =
          static_cast<double>(counts.surface[static_cast<std::size_t>(s)]) / static_cast<double>(counts.surface_total);
      value += a * share;
      if (named && options_.named_surface_presence_share > 0.0) {
        presence = std::max(presence, options_.named_surface_affinity *
                                          std::min(1.0, share / options_.named_surface_presence_share));
      }
    }
    value = std::max(value, presence);
  }
  // Objects in view: related categories add evidence, the target category itself is strong evidence.
  double bonus = 0.0;
  for (const auto& [instance, pixels] : counts.instances) {
    if (static_cast<int>(pixels) < options_.min_object_pixels) continue;
    auto it = appearance_.find(instance);
    std::optional<int> category;
    if (it != appearance_.end()) category = world::CategoryFromName(it->second.category);
    if (!category || *category == target) continue;
    for (const auto& [name, affinity] : affinity_.related[static_cast<std::size_t>(target)]) {
      if (world::CategoryFromName(name) == *category) bonus += options_.related_object_bonus * affinity;
    }
  }
  value = std::clamp(value + std::min(bonus, 2.0 * options_.related_object_bonus), 0.0, 1.0);
  if (TargetCategoryIn(counts, target, appearance_, options_.min_object_pixels)) value = std::max(value, options_.target_in_view_value);
  return value;
}

bool SimulatedVlm::ShowsTargetCategory(const std::string& instruction, const reasoning::Image& image) const {
  Result<ParsedInstruction> parsed = ParseInstruction(instruction);
  if (!parsed.ok() || !image.labels || image.width <= 0 || image.height <= 0) return false;
  const CategoryCounts counts = CountLabels(*image.labels, 0, static_cast<std::size_t>(image.height), 0,
                                            static_cast<std::size_t>(image.width), static_cast<std::size_t>(image.width));
  return TargetCategoryIn(counts, parsed->category, appearance_, options_.min_object_pixels);
}

reasoning::BackendReply SimulatedVlm::Answer(const reasoning::VlmRequest& request, double send_time_s, std::stop_token) {
  Rng rng = RngStreams(seed_).Stream("sim.vlm", request_count_++);
  reasoning::BackendReply reply;
  reply.usage.attempts = 1;
  const reasoning::VlmTask task = reasoning::TaskOf(request);
  const LatencyModel& latency_model = task == reasoning::VlmTask::kTask0   ? options_.task0_latency
                                      : task == reasoning::VlmTask::kTask1 ? options_.task1_latency
                                                                           : options_.task2_latency;
  const double latency = DrawLatency(latency_model, rng);
  reply.usage.latency_s = latency;
  reply.receive_time_s = send_time_s + latency;

  Result<ParsedInstruction> parsed = ParseInstruction(reasoning::InstructionOf(request));
  if (!parsed.ok()) {
    reply.status = InvalidArgument("simulated VLM: " + parsed.status().message());
    return reply;
  }
  const int target = parsed->category;
  nlohmann::json answer;

  if (const auto* r0 = std::get_if<reasoning::Task0Request>(&request)) {
    std::vector<std::string> categories{parsed->category_name};
    auto add = [&](std::string_view name) {
      if (name.empty() || static_cast<int>(categories.size()) >= r0->k) return;
      if (std::find(categories.begin(), categories.end(), name) == categories.end()) categories.emplace_back(name);
    };
    for (std::string_view name : world::CategoryInfoOf(target).confusable_with) add(name);
    for (const auto& [name, affinity] : affinity_.related[static_cast<std::size_t>(target)]) add(name);
    categories.resize(std::min<std::size_t>(categories.size(), static_cast<std::size_t>(std::max(r0->k, 1))));
    answer["categories"] = categories;
  } else if (const auto* r1 = std::get_if<reasoning::Task1Request>(&request)) {
    const std::size_t n = r1->keyframes.size();
    std::vector<double> own(n);
    std::vector<bool> shows_target(n);
    for (std::size_t i = 0; i < n; ++i) {
      Result<double> expected = ExpectedValue(r1->instruction, r1->keyframes[i].image);
      own[i] = std::clamp(*expected + options_.value_noise_stddev * rng.Normal(), 0.0, 1.0);
      shows_target[i] = ShowsTargetCategory(r1->instruction, r1->keyframes[i].image);
    }
    const std::vector<double> scores = ComparativeScores(own, options_, shows_target);
    nlohmann::json values = nlohmann::json::array();
    for (std::size_t i = 0; i < n; ++i) {
      values.push_back({{"image", i + 1}, {"value", std::round(scores[i] * 1000.0) / 1000.0}});
    }
    answer["values"] = values;
  } else {
    const auto& r2 = std::get<reasoning::Task2Request>(request);
    std::vector<Judged> judged;
    for (std::size_t k = 0; k < r2.keyframes.size(); ++k) {
      const reasoning::Image& image = r2.keyframes[k].keyframe.image;
      for (const reasoning::CandidateObject& c : r2.keyframes[k].candidates) {
        Judged j;
        j.keyframe = static_cast<int>(k);
        j.id = c.id;
        j.score = c.score;
        j.shows = "nothing recognisable";
        j.box_height_px = c.box.y_max - c.box.y_min;
        j.image_width_px = image.width;
        if (image.labels && image.width > 0) {
          const auto clampi = [](double x, int hi) { return static_cast<std::size_t>(std::clamp(x, 0.0, static_cast<double>(hi))); };
          const CategoryCounts counts =
              CountLabels(*image.labels, clampi(std::floor(c.box.y_min), image.height), clampi(std::ceil(c.box.y_max), image.height),
                          clampi(std::floor(c.box.x_min), image.width), clampi(std::ceil(c.box.x_max), image.width),
                          static_cast<std::size_t>(image.width));
          std::uint32_t best_instance = 0;
          std::size_t best_pixels = 0;
          for (const auto& [instance, pixels] : counts.instances) {
            if (pixels > best_pixels) {
              best_instance = instance;
              best_pixels = pixels;
            }
          }
          std::optional<int> shown;
          Appearance appearance;
          if (best_instance != 0 && static_cast<int>(best_pixels) >= options_.min_object_pixels) {
            auto it = appearance_.find(best_instance);
            if (it != appearance_.end()) {
              appearance = it->second;
              shown = world::CategoryFromName(appearance.category);
            }
          }
          if (shown) {
            j.quality = options_.ViewQuality(static_cast<double>(best_pixels), image.width);
            j.key = best_instance;
            j.shows = (appearance.colour.empty() ? "" : appearance.colour + " ") +
                      (appearance.type.empty() ? "" : appearance.type + " ") + appearance.category;
            if (*shown == target) {
              const bool colour_ok = parsed->colour.empty() || parsed->colour == appearance.colour;
              const bool type_ok = parsed->type.empty() || parsed->type == appearance.type;
              // "the yellow hydrant on the pavement" is not the yellow hydrant on the lawn.
              const bool place_ok = parsed->surroundings.empty() || appearance.surface == world::SurfaceClass::kUnknown ||
                                    std::find(parsed->surroundings.begin(), parsed->surroundings.end(),
                                              appearance.surface) != parsed->surroundings.end();
              j.kind = colour_ok && type_ok && place_ok ? Judged::kMatch : Judged::kNearMiss;
            } else if (IsLookAlike(*shown, target)) {
              j.kind = Judged::kLookAlike;
            }
          } else {
            // No object in the box: a surface that looks like the target (fence -> bridge, ...)?
            std::size_t best_surface_pixels = 0;
            for (int s = 1; s < world::kSurfaceClassCount; ++s) {
              const std::size_t px = counts.surface[static_cast<std::size_t>(s)];
              if (px <= best_surface_pixels) continue;
              best_surface_pixels = px;
              j.quality = options_.ViewQuality(static_cast<double>(px), image.width);
              // Surfaces have no instance: the candidate's (object-map) id names "this fence".
              j.key = (std::uint64_t{1} << 63) | static_cast<std::uint64_t>(j.id);
              j.shows = std::string(world::NameOf(static_cast<world::SurfaceClass>(s)));
              const std::string_view lookalike = world::InfoOf(static_cast<world::SurfaceClass>(s)).confusable_with;
              j.kind = !lookalike.empty() && world::CategoryFromName(lookalike) == target ? Judged::kLookAlike : Judged::kOther;
            }
          }
        }
        judged.push_back(std::move(j));
      }
    }
    const Judged* pick = nullptr;
    const Judged* best_match = nullptr;
    for (const Judged& j : judged) {
      // Of several views of matches, the clearest one decides (then the detector's score).
      if (j.kind == Judged::kMatch &&
          (best_match == nullptr || j.quality > best_match->quality ||
           (j.quality == best_match->quality && j.score > best_match->score))) {
        best_match = &j;
      }
    }
    std::string why;
    if (best_match != nullptr && rng.Bernoulli(options_.CorrectProbability(best_match->quality))) {
      pick = best_match;
      why = "it shows a " + pick->shows + ", as the instruction asks";
    }
    if (pick == nullptr) {
      for (const Judged& j : judged) {
        if (j.kind != Judged::kLookAlike && j.kind != Judged::kNearMiss) continue;
        if (!IsConfusable(j.key, j.kind == Judged::kNearMiss)) continue;
        if (rng.Bernoulli(options_.FooledProbability(j.quality))) {
          pick = &j;
          why = "it looks like the " + parsed->category_name + " described";
          break;
        }
      }
    }
    if (pick == nullptr && best_match == nullptr) {
      std::vector<const Judged*> others;
      for (const Judged& j : judged) {
        if (j.kind == Judged::kOther) others.push_back(&j);
      }
      if (!others.empty() && rng.Bernoulli(options_.p_false_positive)) {
        pick = others[static_cast<std::size_t>(rng.UniformInt(0, static_cast<std::int64_t>(others.size()) - 1))];
        why = "it may be the " + parsed->category_name;
      }
    }
    if (pick != nullptr && r2.within_m > 0.0) {
      // Judged from apparent size: the target's nominal height over the box's, with a focal length
      // of the assumed camera, and the error of a judgement from one image.
      const double height_m = world::CategoryInfoOf(target).size_m[2];
      const double focal_px = 0.5 * std::max(1, pick->image_width_px) /
                              std::tan(0.5 * options_.assumed_hfov_deg * std::numbers::pi / 180.0);
      const double judged_m = height_m * focal_px / std::max(1.0, pick->box_height_px) *
                              std::exp(options_.distance_log_sigma * rng.Normal());
      if (judged_m > r2.within_m) {
        answer = {{"found", false},
                  {"reason", fmt::format("a {} about {:.0f} m away, farther than {:g} m", parsed->category_name,
                                         judged_m, r2.within_m)}};
        pick = nullptr;
      }
    }
    if (pick != nullptr) {
      answer = {{"found", true}, {"image", pick->keyframe + 1}, {"object_id", pick->id}, {"reason", why}};
    } else if (answer.is_null()) {
      answer = {{"found", false}, {"reason", "no candidate matches '" + r2.instruction + "'"}};
    }
  }
  reply.raw_text = answer.dump();
  return reply;
}

}  // namespace airhunt::sim
