#include "airhunt/replay/codec.hpp"

#include <fmt/format.h>

#include <cmath>
#include <iterator>
#include <limits>

namespace airhunt::replay::internal {
namespace {

// A JSON number into an integer field: false for a value outside T's range (or NaN), which a
// cast would make undefined behaviour (found by fuzzing, issue 23: a primitive's label 7.3e7).
template <class T>
bool ToInteger(double v, T* out) {
  if (!(v >= static_cast<double>(std::numeric_limits<T>::min()) && v <= static_cast<double>(std::numeric_limits<T>::max()))) {
    return false;
  }
  *out = static_cast<T>(v);
  return true;
}

using nlohmann::json;

// Positions are kept to the millimetre and times to the millisecond: finer digits only cost
// bytes (the simulator's own noise is larger) and round numbers print short.
double Round(double x, double step) { return std::isfinite(x) ? std::round(x / step) * step : x; }
double Mm(double x) { return Round(x, 1e-3); }
double Ms(double x) { return Round(x, 1e-3); }

json Vec(const Vec3d& v) { return json::array({Mm(v.x()), Mm(v.y()), Mm(v.z())}); }
json Pose(const PoseYaw& p) { return json::array({Mm(p.p_W.x()), Mm(p.p_W.y()), Mm(p.p_W.z()), Round(p.yaw_rad, 1e-4)}); }

// Field access with messages naming the field.
class Fields {
 public:
  explicit Fields(const json& j) : j_(j) {}
  Status status() const { return status_; }

  const json* Get(const char* name, bool required = true) {
    auto it = j_.find(name);
    if (it == j_.end()) {
      if (required) Fail(fmt::format("missing field '{}'", name));
      return nullptr;
    }
    return &*it;
  }
  double Number(const char* name, double fallback = 0.0, bool required = true) {
    const json* v = Get(name, required);
    if (v == nullptr) return fallback;
    if (!v->is_number()) {
      Fail(fmt::format("field '{}' must be a number, got {}", name, Snippet(*v)));
      return fallback;
    }
    return v->get<double>();
  }
  std::int64_t Integer(const char* name, std::int64_t fallback = 0, bool required = true) {
    const json* v = Get(name, required);
    if (v == nullptr) return fallback;
    if (!v->is_number_integer()) {
      Fail(fmt::format("field '{}' must be an integer, got {}", name, Snippet(*v)));
      return fallback;
    }
    return v->get<std::int64_t>();
  }
  std::uint64_t Unsigned(const char* name) {
    const json* v = Get(name);
    if (v == nullptr) return 0;
    if (!v->is_number_unsigned()) {
      Fail(fmt::format("field '{}' must be a non-negative integer, got {}", name, Snippet(*v)));
      return 0;
    }
    return v->get<std::uint64_t>();
  }
  std::string String(const char* name, bool required = true) {
    const json* v = Get(name, required);
    if (v == nullptr) return "";
    if (!v->is_string()) {
      Fail(fmt::format("field '{}' must be a string, got {}", name, Snippet(*v)));
      return "";
    }
    return v->get<std::string>();
  }
  bool Bool(const char* name) {
    const json* v = Get(name);
    if (v == nullptr) return false;
    if (!v->is_boolean()) {
      Fail(fmt::format("field '{}' must be true or false, got {}", name, Snippet(*v)));
      return false;
    }
    return v->get<bool>();
  }
  std::vector<double> Numbers(const json& v, const char* name, std::size_t n) {
    std::vector<double> out;
    if (!v.is_array() || (n != 0 && v.size() != n)) {
      Fail(n != 0 ? fmt::format("field '{}' must be an array of {} numbers, got {}", name, n, Snippet(v))
                  : fmt::format("field '{}' must be an array of numbers, got {}", name, Snippet(v)));
      return std::vector<double>(n, 0.0);
    }
    for (const json& e : v) {
      if (!e.is_number()) {
        Fail(fmt::format("field '{}' must hold numbers only, got {}", name, Snippet(e)));
        return std::vector<double>(n == 0 ? v.size() : n, 0.0);
      }
      out.push_back(e.get<double>());
    }
    return out;
  }
  Vec3d Vec3(const char* name) {
    const json* v = Get(name);
    if (v == nullptr) return Vec3d::Zero();
    const auto a = Numbers(*v, name, 3);
    return {a[0], a[1], a[2]};
  }
  PoseYaw Pose4(const json& v, const char* name) {
    const auto a = Numbers(v, name, 4);
    PoseYaw p;
    p.p_W = Vec3d(a[0], a[1], a[2]);
    p.yaw_rad = a[3];
    return p;
  }
  PoseYaw Pose4(const char* name) {
    const json* v = Get(name);
    return v == nullptr ? PoseYaw{} : Pose4(*v, name);
  }
  void Fail(std::string m) {
    if (status_.ok()) status_ = ParseError(std::move(m));
  }

  static std::string Snippet(const json& v) {
    std::string s = v.dump();
    if (s.size() > 40) s = s.substr(0, 37) + "...";
    return s;
  }

 private:
  const json& j_;
  Status status_;
};

}  // namespace

json Encode(const ReplayHeader& r) {
  json box = json::array({Mm(r.target_box.min.x()), Mm(r.target_box.min.y()), Mm(r.target_box.min.z()),
                          Mm(r.target_box.max.x()), Mm(r.target_box.max.y()), Mm(r.target_box.max.z())});
  return {{"type", "header"},
          {"format_version", kFormatVersion},
          {"airhunt_version", r.airhunt_version},
          {"world", {{"family", r.world_family}, {"seed", r.world_seed}, {"size_m", r.world_size_m}}},
          {"instruction", r.instruction},
          {"method", r.method},
          {"target", {{"instance_id", r.target_instance_id}, {"description", r.target_description},
                      {"box", r.target_box.IsEmpty() ? json(nullptr) : box}}},
          {"start", Pose(r.start_pose)},
          {"config_hash", r.config_hash},
          {"value_resolution_m", r.value_resolution_m},
          {"metadata", r.metadata}};
}

namespace {

std::uint32_t PackRgb(const std::array<std::uint8_t, 3>& c) {
  return (static_cast<std::uint32_t>(c[0]) << 16) | (static_cast<std::uint32_t>(c[1]) << 8) | c[2];
}
std::array<std::uint8_t, 3> UnpackRgb(std::uint32_t v) {
  return {static_cast<std::uint8_t>((v >> 16) & 255), static_cast<std::uint8_t>((v >> 8) & 255),
          static_cast<std::uint8_t>(v & 255)};
}
double Cm(double x) { return Round(x, 1e-2); }

// Largest ground raster a reader accepts (a 750 m scene at 0.25 m cells).
constexpr std::int64_t kMaxWorldCells = std::int64_t{3000} * 3000;

}  // namespace

json Encode(const WorldRecord& r) {
  json rle = json::array();
  for (std::size_t i = 0; i < r.ground_labels.size();) {
    std::size_t j = i;
    while (j < r.ground_labels.size() && r.ground_labels[j] == r.ground_labels[i]) ++j;
    rle.push_back(r.ground_labels[i]);
    rle.push_back(j - i);
    i = j;
  }
  json palette = json::array();
  for (const auto& [label, rgb] : r.palette) palette.push_back({label, PackRgb(rgb)});
  json prims = json::array();
  for (const WorldPrimitive& p : r.primitives) {
    prims.push_back({static_cast<int>(p.kind), Cm(p.base_W.x()), Cm(p.base_W.y()), Cm(p.base_W.z()), Cm(p.size_m.x()),
                     Cm(p.size_m.y()), Cm(p.size_m.z()), Round(p.yaw_rad, 1e-3), PackRgb(p.rgb), PackRgb(p.top_rgb),
                     p.label, p.instance_id});
  }
  return {{"type", "world"},
          {"size", {r.size_x_m, r.size_y_m}},
          {"ground", {{"cell_m", r.cell_m}, {"nx", r.nx}, {"ny", r.ny}, {"min_xy", {Mm(r.min_xy.x()), Mm(r.min_xy.y())}},
                      {"rle", rle}}},
          {"palette", palette},
          {"prims", prims}};
}

json Encode(const PoseSample& r) {
  return {{"type", "pose"}, {"t", Ms(r.t_s)}, {"p", Pose(r.pose)}, {"v", Vec(r.velocity_W)}};
}

json Encode(const TourRecord& r) {
  json wp = json::array();
  for (const auto& w : r.waypoints) wp.push_back(Pose(w));
  return {{"type", "tour"}, {"t", Ms(r.t_s)}, {"wp", wp}, {"clusters", r.cluster_ids},
          {"cost_s", Ms(r.cost_s)}, {"strategy", r.strategy}};
}

json Encode(const ClusterRecord& r) {
  json cs = json::array();
  for (const auto& c : r.clusters) {
    json o = {{"id", c.id}, {"c", Vec(c.centroid_W)}, {"v", Round(c.value, 1e-4)}, {"n", c.voxel_count}};
    if (c.viewpoint) o["vp"] = Pose(*c.viewpoint);
    cs.push_back(std::move(o));
  }
  return {{"type", "clusters"}, {"t", Ms(r.t_s)}, {"c", cs}};
}

std::string EncodeValuesLine(const ValueSnapshot& r) {
  // One flat integer array (x, y, z, value_q, confidence_q per voxel): gzip squeezes the
  // repeated digits of neighbouring keys far better than it would objects with names. Keys are
  // delta-coded against the previous voxel: sorted keys become runs of "1,0,0". The array is
  // printed directly (a snapshot holds up to ~10^6 integers; as json values they cost more
  // time than the rest of the recording).
  const json head = {{"type", "values"}, {"t", Ms(r.t_s)}, {"res", r.resolution_m}, {"full", r.full}, {"vox", json::array()}};
  std::string line = head.dump();
  // Keys print sorted, "vox" last: the text ends with `"vox":[]}`.
  line.resize(line.size() - 2);
  fmt::memory_buffer buf;
  std::int32_t px = 0, py = 0, pz = 0;
  bool first = true;
  for (const auto& v : r.voxels) {
    fmt::format_to(std::back_inserter(buf), "{}{},{},{},{},{}", first ? "" : ",", v.x - px, v.y - py, v.z - pz,
                   static_cast<int>(v.value_q), static_cast<int>(v.confidence_q));
    first = false;
    px = v.x;
    py = v.y;
    pz = v.z;
  }
  line.append(buf.data(), buf.size());
  line += "]}";
  return line;
}

json Encode(const ValueSnapshot& r) { return json::parse(EncodeValuesLine(r)); }

json Encode(const DetectionRecord& r) {
  return {{"type", "detection"}, {"t", Ms(r.t_s)}, {"camera", r.camera}, {"category", r.category},
          {"score", Round(r.score, 1e-4)}, {"p", Vec(r.p_W)}, {"box", r.box_px}, {"instance", r.instance_id}};
}

json Encode(const ObjectRecord& r) {
  return {{"type", "object"}, {"t", Ms(r.t_s)}, {"id", r.object_id}, {"category", r.category},
          {"p", Vec(r.p_W)}, {"size", Vec(r.size_m)}, {"confidence", Round(r.confidence, 1e-4)},
          {"observations", r.observations}, {"status", r.status}};
}

json Encode(const VlmQueryRecord& r) {
  return {{"type", "vlm"}, {"send_t", Ms(r.send_time_s)}, {"recv_t", Ms(r.receive_time_s)},
          {"task", r.task}, {"status", r.status}, {"detail", r.detail}};
}

json Encode(const StateTransition& r) {
  return {{"type", "transition"}, {"t", Ms(r.t_s)}, {"from", r.from}, {"to", r.to}, {"reason", r.reason}};
}

json Encode(const FrameRecord& r) {
  json j = {{"type", "frame"}, {"t", Ms(r.t_s)}, {"camera", r.camera}, {"pose", Pose(r.camera_pose)},
            {"w", r.width}, {"h", r.height}, {"format", r.format}, {"data", Base64Encode(r.bytes)}, {"note", r.note}};
  if (r.taken_t_s) j["taken_t"] = Ms(*r.taken_t_s);
  return j;
}

json Encode(const EpisodeEnd& r) {
  return {{"type", "end"}, {"t", Ms(r.t_s)}, {"outcome", r.outcome}, {"metrics", r.metrics}};
}

Status DecodeInto(const json& j, bool skip_frame_bytes, ReplayLog* log) {
  if (!j.is_object()) return ParseError("a record must be a JSON object, got " + Fields::Snippet(j));
  Fields f(j);
  const std::string type = f.String("type");
  if (!f.status().ok()) return f.status();
  if (type == "header") {
    ReplayHeader& h = log->header;
    h.format_version = static_cast<int>(f.Integer("format_version"));
    if (f.status().ok() && h.format_version > kFormatVersion) {
      return ParseError(fmt::format("format_version {} is newer than this reader's {}; update airhunt",
                                    h.format_version, kFormatVersion));
    }
    if (f.status().ok() && h.format_version < 1) {
      return ParseError(fmt::format("format_version {} must be >= 1", h.format_version));
    }
    h.airhunt_version = f.String("airhunt_version");
    if (const json* w = f.Get("world"); w != nullptr) {
      if (!w->is_object()) return ParseError("field 'world' must be an object");
      Fields wf(*w);
      h.world_family = wf.String("family");
      h.world_seed = wf.Unsigned("seed");
      h.world_size_m = wf.Number("size_m");
      AIRHUNT_RETURN_IF_ERROR(wf.status().WithContext("world"));
    }
    h.instruction = f.String("instruction");
    h.method = f.String("method");
    if (const json* t = f.Get("target"); t != nullptr) {
      if (!t->is_object()) return ParseError("field 'target' must be an object");
      Fields tf(*t);
      h.target_instance_id = static_cast<std::uint32_t>(tf.Unsigned("instance_id"));
      h.target_description = tf.String("description");
      if (const json* b = tf.Get("box"); b != nullptr && !b->is_null()) {
        const auto a = tf.Numbers(*b, "box", 6);
        h.target_box = Aabb{Vec3d(a[0], a[1], a[2]), Vec3d(a[3], a[4], a[5])};
      }
      AIRHUNT_RETURN_IF_ERROR(tf.status().WithContext("target"));
    }
    h.start_pose = f.Pose4("start");
    h.config_hash = f.String("config_hash");
    h.value_resolution_m = f.Number("value_resolution_m");
    if (const json* m = f.Get("metadata", false); m != nullptr) h.metadata = *m;
    return f.status();
  }
  if (type == "world") {
    if (log->world) return ParseError("a second world record");
    WorldRecord w;
    const json* size = f.Get("size");
    const json* ground = f.Get("ground");
    const json* palette = f.Get("palette");
    const json* prims = f.Get("prims");
    AIRHUNT_RETURN_IF_ERROR(f.status());
    const auto sz = f.Numbers(*size, "size", 2);
    w.size_x_m = sz[0];
    w.size_y_m = sz[1];
    if (!ground->is_object()) return ParseError("field 'ground' must be an object");
    Fields g(*ground);
    w.cell_m = g.Number("cell_m");
    const std::int64_t nx = g.Integer("nx"), ny = g.Integer("ny");
    const json* min_xy = g.Get("min_xy");
    const json* rle = g.Get("rle");
    AIRHUNT_RETURN_IF_ERROR(g.status().WithContext("ground"));
    const auto mn = g.Numbers(*min_xy, "min_xy", 2);
    w.min_xy = Vec2d(mn[0], mn[1]);
    AIRHUNT_RETURN_IF_ERROR(g.status().WithContext("ground"));
    if (!(w.cell_m > 0.0) || nx < 0 || ny < 0 || nx * ny > kMaxWorldCells) {
      return ParseError(fmt::format("ground raster {} x {} cells of {} m: needs cell_m > 0 and at most {} cells", nx, ny,
                                    w.cell_m, kMaxWorldCells));
    }
    w.nx = static_cast<int>(nx);
    w.ny = static_cast<int>(ny);
    if (!rle->is_array() || rle->size() % 2 != 0) return ParseError("ground: field 'rle' must be pairs of integers");
    w.ground_labels.reserve(static_cast<std::size_t>(nx * ny));
    for (std::size_t i = 0; i < rle->size(); i += 2) {
      const json& l = (*rle)[i];
      const json& n = (*rle)[i + 1];
      if (!l.is_number_unsigned() || !n.is_number_unsigned() || l.get<std::uint64_t>() > 0xFFFF ||
          w.ground_labels.size() + n.get<std::uint64_t>() > static_cast<std::uint64_t>(nx * ny)) {
        return ParseError(fmt::format("ground: run {} of 'rle' ({}, {}) is not a label and a count within {} cells",
                                      i / 2, l.dump(), n.dump(), nx * ny));
      }
      w.ground_labels.insert(w.ground_labels.end(), n.get<std::size_t>(), l.get<std::uint16_t>());
    }
    if (w.ground_labels.size() != static_cast<std::size_t>(nx * ny)) {
      return ParseError(fmt::format("ground: 'rle' covers {} cells, the raster has {}", w.ground_labels.size(), nx * ny));
    }
    if (!palette->is_array()) return ParseError("field 'palette' must be an array");
    for (const json& e : *palette) {
      if (!e.is_array() || e.size() != 2 || !e[0].is_number_unsigned() || !e[1].is_number_unsigned()) {
        return ParseError("palette: entries must be [label, rgb], got " + Fields::Snippet(e));
      }
      w.palette.emplace_back(e[0].get<std::uint16_t>(), UnpackRgb(e[1].get<std::uint32_t>()));
    }
    if (!prims->is_array()) return ParseError("field 'prims' must be an array");
    for (std::size_t i = 0; i < prims->size(); ++i) {
      const auto a = f.Numbers((*prims)[i], "prims", 12);
      AIRHUNT_RETURN_IF_ERROR(f.status().WithContext(fmt::format("primitive {}", i)));
      if (a[0] != 0 && a[0] != 1 && a[0] != 2) return ParseError(fmt::format("primitive {}: kind {} is not 0, 1 or 2", i, a[0]));
      WorldPrimitive p;
      p.kind = static_cast<WorldPrimitive::Kind>(static_cast<int>(a[0]));
      p.base_W = Vec3d(a[1], a[2], a[3]);
      p.size_m = Vec3d(a[4], a[5], a[6]);
      p.yaw_rad = a[7];
      std::uint32_t rgb = 0, top_rgb = 0;
      if (!ToInteger(a[8], &rgb) || !ToInteger(a[9], &top_rgb) || !ToInteger(a[10], &p.label) ||
          !ToInteger(a[11], &p.instance_id)) {
        return ParseError(fmt::format("primitive {}: rgb {}, top rgb {}, label {} or instance {} out of range", i, a[8],
                                      a[9], a[10], a[11]));
      }
      p.rgb = UnpackRgb(rgb);
      p.top_rgb = UnpackRgb(top_rgb);
      w.primitives.push_back(p);
    }
    log->world = std::move(w);
    return Status::Ok();
  }
  if (type == "pose") {
    PoseSample r;
    r.t_s = f.Number("t");
    r.pose = f.Pose4("p");
    r.velocity_W = f.Vec3("v");
    AIRHUNT_RETURN_IF_ERROR(f.status());
    log->poses.push_back(r);
    return Status::Ok();
  }
  if (type == "tour") {
    TourRecord r;
    r.t_s = f.Number("t");
    if (const json* wp = f.Get("wp"); wp != nullptr) {
      if (!wp->is_array()) return ParseError("field 'wp' must be an array of [x, y, z, yaw]");
      for (const json& w : *wp) r.waypoints.push_back(f.Pose4(w, "wp"));
    }
    if (const json* cs = f.Get("clusters"); cs != nullptr) {
      for (double c : f.Numbers(*cs, "clusters", 0)) {
        int id = 0;
        if (!ToInteger(c, &id)) return ParseError(fmt::format("field 'clusters': {} is not a cluster id", c));
        r.cluster_ids.push_back(id);
      }
    }
    r.cost_s = f.Number("cost_s");
    r.strategy = f.String("strategy");
    AIRHUNT_RETURN_IF_ERROR(f.status());
    log->tours.push_back(std::move(r));
    return Status::Ok();
  }
  if (type == "clusters") {
    ClusterRecord r;
    r.t_s = f.Number("t");
    if (const json* cs = f.Get("c"); cs != nullptr) {
      if (!cs->is_array()) return ParseError("field 'c' must be an array of clusters");
      for (const json& c : *cs) {
        if (!c.is_object()) return ParseError("field 'c' must hold objects, got " + Fields::Snippet(c));
        Fields cf(c);
        // Filled in place: copying a local with an optional trips GCC 12's maybe-uninitialized.
        FrontierCluster& fc = r.clusters.emplace_back();
        fc.id = static_cast<int>(cf.Integer("id"));
        fc.centroid_W = cf.Vec3("c");
        fc.value = cf.Number("v");
        fc.voxel_count = static_cast<int>(cf.Integer("n"));
        if (const json* vp = cf.Get("vp", false); vp != nullptr) fc.viewpoint = cf.Pose4(*vp, "vp");
        AIRHUNT_RETURN_IF_ERROR(cf.status().WithContext(fmt::format("cluster {}", r.clusters.size() - 1)));
      }
    }
    AIRHUNT_RETURN_IF_ERROR(f.status());
    log->clusters.push_back(std::move(r));
    return Status::Ok();
  }
  if (type == "values") {
    ValueSnapshot r;
    r.t_s = f.Number("t");
    r.resolution_m = f.Number("res");
    r.full = f.Bool("full");
    AIRHUNT_RETURN_IF_ERROR(f.status());
    const json* vox = f.Get("vox");
    if (vox == nullptr) return f.status();
    if (!vox->is_array() || vox->size() % 5 != 0) {
      return ParseError(fmt::format("field 'vox' must be an array of 5 integers per voxel, got {} numbers",
                                    vox->is_array() ? vox->size() : 0));
    }
    r.voxels.resize(vox->size() / 5);
    std::int64_t px = 0, py = 0, pz = 0;
    for (std::size_t i = 0; i < r.voxels.size(); ++i) {
      std::int64_t a[5];
      for (std::size_t k = 0; k < 5; ++k) {
        const json& e = (*vox)[5 * i + k];
        if (!e.is_number_integer()) {
          return ParseError(fmt::format("field 'vox' voxel {} holds {}, not an integer", i, Fields::Snippet(e)));
        }
        a[k] = e.get<std::int64_t>();
      }
      if (a[3] < 0 || a[3] > 255 || a[4] < 0 || a[4] > 255) {
        return ParseError(fmt::format("field 'vox' voxel {}: value {} / confidence {} outside 0..255", i, a[3], a[4]));
      }
      px += a[0];
      py += a[1];
      pz += a[2];
      constexpr std::int64_t kLimit = std::int64_t{1} << 30;
      if (std::abs(px) > kLimit || std::abs(py) > kLimit || std::abs(pz) > kLimit) {
        return ParseError(fmt::format("field 'vox' voxel {}: key ({}, {}, {}) out of range", i, px, py, pz));
      }
      r.voxels[i] = {static_cast<std::int32_t>(px), static_cast<std::int32_t>(py), static_cast<std::int32_t>(pz),
                     static_cast<std::uint8_t>(a[3]), static_cast<std::uint8_t>(a[4])};
    }
    log->values.push_back(std::move(r));
    return Status::Ok();
  }
  if (type == "detection") {
    DetectionRecord r;
    r.t_s = f.Number("t");
    r.camera = f.String("camera");
    r.category = f.String("category");
    r.score = f.Number("score");
    r.p_W = f.Vec3("p");
    if (const json* b = f.Get("box"); b != nullptr) {
      const auto a = f.Numbers(*b, "box", 4);
      for (std::size_t k = 0; k < 4; ++k) {
        if (!ToInteger(a[k], &r.box_px[k])) return ParseError(fmt::format("field 'box': {} is not a pixel", a[k]));
      }
    }
    r.instance_id = static_cast<std::uint32_t>(f.Unsigned("instance"));
    AIRHUNT_RETURN_IF_ERROR(f.status());
    log->detections.push_back(std::move(r));
    return Status::Ok();
  }
  if (type == "object") {
    ObjectRecord r;
    r.t_s = f.Number("t");
    r.object_id = static_cast<int>(f.Integer("id"));
    r.category = f.String("category");
    r.p_W = f.Vec3("p");
    r.size_m = f.Vec3("size");
    r.confidence = f.Number("confidence");
    r.observations = static_cast<int>(f.Integer("observations"));
    r.status = f.String("status");
    AIRHUNT_RETURN_IF_ERROR(f.status());
    log->objects.push_back(std::move(r));
    return Status::Ok();
  }
  if (type == "vlm") {
    VlmQueryRecord r;
    r.send_time_s = f.Number("send_t");
    r.receive_time_s = f.Number("recv_t");
    r.task = f.String("task");
    r.status = f.String("status");
    if (const json* d = f.Get("detail", false); d != nullptr) r.detail = *d;
    AIRHUNT_RETURN_IF_ERROR(f.status());
    log->vlm_queries.push_back(std::move(r));
    return Status::Ok();
  }
  if (type == "transition") {
    StateTransition r;
    r.t_s = f.Number("t");
    r.from = f.String("from");
    r.to = f.String("to");
    r.reason = f.String("reason");
    AIRHUNT_RETURN_IF_ERROR(f.status());
    log->transitions.push_back(std::move(r));
    return Status::Ok();
  }
  if (type == "frame") {
    FrameRecord r;
    r.t_s = f.Number("t");
    r.camera = f.String("camera");
    r.camera_pose = f.Pose4("pose");
    r.width = static_cast<int>(f.Integer("w"));
    r.height = static_cast<int>(f.Integer("h"));
    r.format = f.String("format");
    const std::string data = f.String("data");
    r.note = f.String("note", false);
    if (f.Get("taken_t", false) != nullptr) r.taken_t_s = f.Number("taken_t");
    AIRHUNT_RETURN_IF_ERROR(f.status());
    if (r.format != "jpeg" && r.format != "png") {
      return ParseError(fmt::format("field 'format' must be \"jpeg\" or \"png\", got \"{}\"", r.format));
    }
    if (!skip_frame_bytes) {
      auto bytes = Base64Decode(data);
      if (!bytes.ok()) return bytes.status().WithContext("field 'data'");
      r.bytes = std::move(bytes).value();
    }
    log->frames.push_back(std::move(r));
    return Status::Ok();
  }
  if (type == "end") {
    EpisodeEnd r;
    r.t_s = f.Number("t");
    r.outcome = f.String("outcome");
    if (const json* m = f.Get("metrics", false); m != nullptr) r.metrics = *m;
    AIRHUNT_RETURN_IF_ERROR(f.status());
    log->end = std::move(r);
    return Status::Ok();
  }
  return ParseError(fmt::format("unknown record type \"{}\"", type));
}

std::string FindNonFinite(const json& j) {
  if (j.is_number_float()) return std::isfinite(j.get<double>()) ? "" : "/";
  if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) {
      if (std::string p = FindNonFinite(j[i]); !p.empty()) return fmt::format("/{}{}", i, p == "/" ? "" : p);
    }
  } else if (j.is_object()) {
    for (const auto& [k, v] : j.items()) {
      if (std::string p = FindNonFinite(v); !p.empty()) return "/" + k + (p == "/" ? "" : p);
    }
  }
  return "";
}

namespace {
constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
}  // namespace

std::string Base64Encode(const std::vector<std::uint8_t>& bytes) {
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t b0 = bytes[i];
    const std::uint32_t b1 = i + 1 < bytes.size() ? bytes[i + 1] : 0;
    const std::uint32_t b2 = i + 2 < bytes.size() ? bytes[i + 2] : 0;
    const std::uint32_t n = (b0 << 16) | (b1 << 8) | b2;
    out.push_back(kAlphabet[(n >> 18) & 63]);
    out.push_back(kAlphabet[(n >> 12) & 63]);
    out.push_back(i + 1 < bytes.size() ? kAlphabet[(n >> 6) & 63] : '=');
    out.push_back(i + 2 < bytes.size() ? kAlphabet[n & 63] : '=');
  }
  return out;
}

Result<std::vector<std::uint8_t>> Base64Decode(const std::string& text) {
  if (text.size() % 4 != 0) return ParseError(fmt::format("base64 length {} is not a multiple of 4", text.size()));
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  };
  std::vector<std::uint8_t> out;
  out.reserve(text.size() / 4 * 3);
  for (std::size_t i = 0; i < text.size(); i += 4) {
    int v[4];
    int pad = 0;
    for (int k = 0; k < 4; ++k) {
      const char c = text[i + static_cast<std::size_t>(k)];
      if (c == '=' && i + 4 == text.size() && k >= 2) {
        v[k] = 0;
        ++pad;
        continue;
      }
      if (pad > 0 || (v[k] = value(c)) < 0) {
        return ParseError(fmt::format("invalid base64 character '{}' at offset {}", c, i + static_cast<std::size_t>(k)));
      }
    }
    const std::uint32_t n = (static_cast<std::uint32_t>(v[0]) << 18) | (static_cast<std::uint32_t>(v[1]) << 12) |
                            (static_cast<std::uint32_t>(v[2]) << 6) | static_cast<std::uint32_t>(v[3]);
    out.push_back(static_cast<std::uint8_t>(n >> 16));
    if (pad < 2) out.push_back(static_cast<std::uint8_t>((n >> 8) & 0xFF));
    if (pad < 1) out.push_back(static_cast<std::uint8_t>(n & 0xFF));
  }
  return out;
}

}  // namespace airhunt::replay::internal
