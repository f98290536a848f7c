#include "airhunt/world/scene_io.hpp"

#include <fmt/format.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <nlohmann/json.hpp>

#include "airhunt/core/input_file.hpp"
#include "airhunt/core/output_file.hpp"

namespace airhunt::world {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr char kMagic[8] = {'A', 'H', 'M', 'E', 'S', 'H', '0', '1'};

template <class T>
void WritePod(std::ostream& out, const T& v) {
  out.write(reinterpret_cast<const char*>(&v), sizeof(T));
}

// Reads typed fields out of a JSON object, recording the first error with its key path.
class Reader {
 public:
  Reader(std::string file) : file_(std::move(file)) {}
  const json* Get(const json& obj, const std::string& key, const std::string& path) {
    if (!error_.ok()) return nullptr;
    if (!obj.is_object() || !obj.contains(key)) {
      Fail(fmt::format("missing key '{}{}'", path, key));
      return nullptr;
    }
    return &obj.at(key);
  }
  double Number(const json& obj, const std::string& key, const std::string& path = "") {
    const json* v = Get(obj, key, path);
    if (v == nullptr) return 0.0;
    if (!v->is_number()) {
      Fail(fmt::format("key '{}{}' must be a number, got {}", path, key, v->dump()));
      return 0.0;
    }
    return v->get<double>();
  }
  std::uint64_t Unsigned(const json& obj, const std::string& key, const std::string& path = "") {
    const json* v = Get(obj, key, path);
    if (v == nullptr) return 0;
    if (!v->is_number_unsigned() && !(v->is_number_integer() && v->get<std::int64_t>() >= 0)) {
      Fail(fmt::format("key '{}{}' must be a non-negative integer, got {}", path, key, v->dump()));
      return 0;
    }
    return v->get<std::uint64_t>();
  }
  std::string String(const json& obj, const std::string& key, const std::string& path = "") {
    const json* v = Get(obj, key, path);
    if (v == nullptr) return "";
    if (!v->is_string()) {
      Fail(fmt::format("key '{}{}' must be a string, got {}", path, key, v->dump()));
      return "";
    }
    return v->get<std::string>();
  }
  std::vector<double> Numbers(const json& obj, const std::string& key, std::size_t n, const std::string& path = "") {
    const json* v = Get(obj, key, path);
    std::vector<double> out(n, 0.0);
    if (v == nullptr) return out;
    if (!v->is_array() || v->size() != n) {
      Fail(fmt::format("key '{}{}' must be an array of {} numbers, got {}", path, key, n, v->dump()));
      return out;
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (!(*v)[i].is_number()) {
        Fail(fmt::format("key '{}{}[{}]' must be a number, got {}", path, key, i, (*v)[i].dump()));
        return out;
      }
      out[i] = (*v)[i].get<double>();
    }
    return out;
  }
  void Fail(const std::string& what) {
    if (error_.ok()) error_ = ParseError(fmt::format("scene file '{}': {}", file_, what));
  }
  [[nodiscard]] const Status& error() const { return error_; }

 private:
  std::string file_;
  Status error_;
};

}  // namespace

Status SaveScene(const Scene& scene, const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return IoError(fmt::format("cannot create scene directory '{}': {}", dir, ec.message()));
  json j;
  j["format"] = "airhunt-scene";
  j["version"] = kSceneFormatVersion;
  j["family"] = scene.family;
  j["seed"] = scene.seed;
  j["size_x_m"] = scene.size_x_m;
  j["size_y_m"] = scene.size_y_m;
  j["flight_volume"] = {{"min_xy", {scene.flight_volume.min_xy.x(), scene.flight_volume.min_xy.y()}},
                        {"max_xy", {scene.flight_volume.max_xy.x(), scene.flight_volume.max_xy.y()}},
                        {"min_altitude_m", scene.flight_volume.min_altitude_m},
                        {"max_altitude_m", scene.flight_volume.max_altitude_m}};
  j["mesh"] = {{"file", kSceneMeshName},
               {"vertices", scene.mesh.vertices.size()},
               {"triangles", scene.mesh.triangles.size()}};
  json names = json::object();
  for (int c = 0; c < kSurfaceClassCount; ++c) names[std::to_string(c)] = LabelName(static_cast<Label>(c));
  for (int c = 0; c < CategoryCount(); ++c) names[std::to_string(LabelOfCategory(c))] = LabelName(LabelOfCategory(c));
  j["labels"] = names;
  j["instance_labels"] = scene.instance_labels;
  json objs = json::array();
  for (const SceneObject& o : scene.objects) {
    objs.push_back({{"instance_id", o.instance_id},
                    {"category", CategoryInfoOf(o.category).name},
                    {"colour", o.colour},
                    {"type", o.type},
                    {"p_W", {o.p_W.x(), o.p_W.y(), o.p_W.z()}},
                    {"yaw_rad", o.yaw_rad},
                    {"size_m", {o.size_m.x(), o.size_m.y(), o.size_m.z()}},
                    {"surface", NameOf(o.surface)},
                    {"distractor_of", o.distractor_of},
                    {"distractor_kind", DistractorKindName(o.distractor_kind)}});
  }
  j["objects"] = objs;
  j["hash"] = HashToHex(scene.Hash());

  const std::string json_path = (fs::path(dir) / kSceneJsonName).string();
  AIRHUNT_RETURN_IF_ERROR(
      WriteFileAtomically(json_path, j.dump(1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n"));
  const std::string mesh_path = (fs::path(dir) / kSceneMeshName).string();
  std::ostringstream out(std::ios::binary);
  out.write(kMagic, 8);
  WritePod(out, static_cast<std::uint32_t>(kSceneFormatVersion));
  WritePod(out, static_cast<std::uint32_t>(0));
  WritePod(out, static_cast<std::uint64_t>(scene.mesh.vertices.size()));
  WritePod(out, static_cast<std::uint64_t>(scene.mesh.triangles.size()));
  for (const Vec3f& v : scene.mesh.vertices) out.write(reinterpret_cast<const char*>(v.data()), 12);
  out.write(reinterpret_cast<const char*>(scene.mesh.triangles.data()),
            static_cast<std::streamsize>(scene.mesh.triangles.size() * sizeof(Triangle)));
  out.write(reinterpret_cast<const char*>(scene.mesh.labels.data()),
            static_cast<std::streamsize>(scene.mesh.labels.size() * sizeof(Label)));
  out.write(reinterpret_cast<const char*>(scene.mesh.instances.data()),
            static_cast<std::streamsize>(scene.mesh.instances.size() * sizeof(std::uint32_t)));
  out.write(reinterpret_cast<const char*>(scene.mesh.colours.data()),
            static_cast<std::streamsize>(scene.mesh.colours.size() * sizeof(Rgb)));
  return WriteFileAtomically(mesh_path, std::move(out).str());
}

namespace {

Status ReadMesh(const std::string& path, std::uint64_t nv, std::uint64_t nt, Mesh* mesh) {
  AIRHUNT_RETURN_IF_ERROR(CheckInputFile(path, "mesh file"));
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return NotFound(fmt::format("mesh file '{}' does not exist or cannot be read", path));
  const auto file_size = static_cast<std::uint64_t>(in.tellg());
  in.seekg(0);
  const std::uint64_t header = 8 + 4 + 4 + 8 + 8;
  if (file_size < header) {
    return ParseError(fmt::format("mesh file '{}': {} bytes is shorter than the {}-byte header", path, file_size, header));
  }
  char magic[8];
  in.read(magic, 8);
  if (std::memcmp(magic, kMagic, 8) != 0) {
    return ParseError(fmt::format("mesh file '{}': bad magic (expected 'AHMESH01')", path));
  }
  std::uint32_t version = 0, reserved = 0;
  std::uint64_t fnv = 0, fnt = 0;
  in.read(reinterpret_cast<char*>(&version), 4);
  in.read(reinterpret_cast<char*>(&reserved), 4);
  in.read(reinterpret_cast<char*>(&fnv), 8);
  in.read(reinterpret_cast<char*>(&fnt), 8);
  if (version != static_cast<std::uint32_t>(kSceneFormatVersion)) {
    return ParseError(fmt::format("mesh file '{}': version {} is not supported (expected {})", path, version,
                                  kSceneFormatVersion));
  }
  if (fnv != nv || fnt != nt) {
    return ParseError(fmt::format("mesh file '{}': holds {} vertices and {} triangles but scene.json says {} and {}",
                                  path, fnv, fnt, nv, nt));
  }
  // Each count is bounded by the file's size before the products are formed: counts from a
  // corrupt header could otherwise wrap the sum back to the file's size and reach resize().
  constexpr std::uint64_t kVertexBytes = 12;
  constexpr std::uint64_t kTriangleBytes = 12 + 2 + 4 + 3;
  const std::uint64_t body = file_size - header;
  if (nv > body / kVertexBytes) {
    return ParseError(fmt::format("mesh file '{}': field 'vertices' = {} needs {} bytes each, more than the file's {} "
                                  "bytes (corrupt header)",
                                  path, nv, kVertexBytes, file_size));
  }
  if (nt > body / kTriangleBytes) {
    return ParseError(fmt::format("mesh file '{}': field 'triangles' = {} needs {} bytes each, more than the file's {} "
                                  "bytes (corrupt header)",
                                  path, nt, kTriangleBytes, file_size));
  }
  const std::uint64_t expected = header + nv * kVertexBytes + nt * kTriangleBytes;
  if (file_size != expected) {
    return ParseError(fmt::format("mesh file '{}': size is {} bytes, expected {} (truncated or corrupt)", path,
                                  file_size, expected));
  }
  mesh->vertices.resize(nv);
  for (auto& v : mesh->vertices) in.read(reinterpret_cast<char*>(v.data()), 12);
  mesh->triangles.resize(nt);
  mesh->labels.resize(nt);
  mesh->instances.resize(nt);
  mesh->colours.resize(nt);
  in.read(reinterpret_cast<char*>(mesh->triangles.data()), static_cast<std::streamsize>(nt * sizeof(Triangle)));
  in.read(reinterpret_cast<char*>(mesh->labels.data()), static_cast<std::streamsize>(nt * sizeof(Label)));
  in.read(reinterpret_cast<char*>(mesh->instances.data()), static_cast<std::streamsize>(nt * 4));
  in.read(reinterpret_cast<char*>(mesh->colours.data()), static_cast<std::streamsize>(nt * sizeof(Rgb)));
  if (!in) return IoError(fmt::format("mesh file '{}': read failed", path));
  return Status::Ok();
}

}  // namespace

Result<Scene> LoadScene(const std::string& dir) {
  if (!fs::is_directory(dir)) return NotFound(fmt::format("scene directory '{}' does not exist", dir));
  const std::string json_path = (fs::path(dir) / kSceneJsonName).string();
  AIRHUNT_RETURN_IF_ERROR(CheckInputFile(json_path, "scene file", kMaxSceneJsonBytes));
  std::ifstream in(json_path);
  if (!in) return NotFound(fmt::format("scene file '{}' does not exist or cannot be read", json_path));
  json j;
  try {
    j = json::parse(in);
  } catch (const json::parse_error& e) {
    return ParseError(fmt::format("scene file '{}': malformed JSON at byte {}: {}", json_path, e.byte, e.what()));
  } catch (const json::exception& e) {  // out_of_range: a number beyond a double (1e400)
    return ParseError(fmt::format("scene file '{}': malformed JSON: {}", json_path, e.what()));
  }
  Reader r(json_path);
  if (!j.is_object()) return ParseError(fmt::format("scene file '{}': top level must be an object", json_path));
  if (r.String(j, "format") != "airhunt-scene" && r.error().ok()) {
    r.Fail(fmt::format("key 'format' must be \"airhunt-scene\", got {}", j["format"].dump()));
  }
  const std::uint64_t version = r.Unsigned(j, "version");
  if (r.error().ok() && version != static_cast<std::uint64_t>(kSceneFormatVersion)) {
    r.Fail(fmt::format("version {} is not supported (expected {})", version, kSceneFormatVersion));
  }
  Scene scene;
  scene.family = r.String(j, "family");
  scene.seed = r.Unsigned(j, "seed");
  scene.size_x_m = r.Number(j, "size_x_m");
  scene.size_y_m = r.Number(j, "size_y_m");
  if (const json* fv = r.Get(j, "flight_volume", "")) {
    const auto lo = r.Numbers(*fv, "min_xy", 2, "flight_volume.");
    const auto hi = r.Numbers(*fv, "max_xy", 2, "flight_volume.");
    scene.flight_volume.min_xy = Vec2d(lo[0], lo[1]);
    scene.flight_volume.max_xy = Vec2d(hi[0], hi[1]);
    scene.flight_volume.min_altitude_m = r.Number(*fv, "min_altitude_m", "flight_volume.");
    scene.flight_volume.max_altitude_m = r.Number(*fv, "max_altitude_m", "flight_volume.");
  }
  std::string mesh_file;
  std::uint64_t nv = 0, nt = 0;
  if (const json* m = r.Get(j, "mesh", "")) {
    mesh_file = r.String(*m, "file", "mesh.");
    nv = r.Unsigned(*m, "vertices", "mesh.");
    nt = r.Unsigned(*m, "triangles", "mesh.");
    if (r.error().ok() && (mesh_file.empty() || mesh_file.find('/') != std::string::npos)) {
      r.Fail(fmt::format("key 'mesh.file' must be a plain file name, got '{}'", mesh_file));
    }
  }
  if (const json* il = r.Get(j, "instance_labels", "")) {
    if (!il->is_array()) {
      r.Fail("key 'instance_labels' must be an array");
    } else {
      scene.instance_labels.reserve(il->size());
      for (std::size_t i = 0; i < il->size() && r.error().ok(); ++i) {
        const json& v = (*il)[i];
        if (!v.is_number_unsigned() || v.get<std::uint64_t>() > 0xFFFF) {
          r.Fail(fmt::format("key 'instance_labels[{}]' must be a label id in [0, 65535], got {}", i, v.dump()));
        } else {
          scene.instance_labels.push_back(static_cast<Label>(v.get<std::uint64_t>()));
        }
      }
    }
  }
  if (const json* objs = r.Get(j, "objects", "")) {
    if (!objs->is_array()) r.Fail("key 'objects' must be an array");
    for (std::size_t i = 0; r.error().ok() && objs->is_array() && i < objs->size(); ++i) {
      const json& o = (*objs)[i];
      const std::string path = fmt::format("objects[{}].", i);
      SceneObject so;
      so.instance_id = static_cast<std::uint32_t>(r.Unsigned(o, "instance_id", path));
      const std::string cat = r.String(o, "category", path);
      if (r.error().ok()) {
        if (const auto c = CategoryFromName(cat)) {
          so.category = *c;
        } else {
          r.Fail(fmt::format("key '{}category': unknown category '{}'", path, cat));
        }
      }
      so.colour = r.String(o, "colour", path);
      so.type = r.String(o, "type", path);
      const auto p = r.Numbers(o, "p_W", 3, path);
      so.p_W = Vec3d(p[0], p[1], p[2]);
      so.yaw_rad = r.Number(o, "yaw_rad", path);
      const auto s = r.Numbers(o, "size_m", 3, path);
      so.size_m = Vec3d(s[0], s[1], s[2]);
      const std::string surface = r.String(o, "surface", path);
      if (r.error().ok()) {
        if (const auto sc = SurfaceClassFromName(surface)) {
          so.surface = *sc;
        } else {
          r.Fail(fmt::format("key '{}surface': unknown surface class '{}'", path, surface));
        }
      }
      so.distractor_of = static_cast<std::uint32_t>(r.Unsigned(o, "distractor_of", path));
      const std::string kind = r.String(o, "distractor_kind", path);
      bool kind_ok = false;
      for (auto k : {DistractorKind::kNone, DistractorKind::kOtherColour, DistractorKind::kOtherType,
                     DistractorKind::kLookAlike}) {
        if (kind == DistractorKindName(k)) {
          so.distractor_kind = k;
          kind_ok = true;
        }
      }
      if (r.error().ok() && !kind_ok) r.Fail(fmt::format("key '{}distractor_kind': unknown value '{}'", path, kind));
      scene.objects.push_back(std::move(so));
    }
  }
  const std::string hash_text = r.String(j, "hash");
  AIRHUNT_RETURN_IF_ERROR(r.error());
  AIRHUNT_RETURN_IF_ERROR(ReadMesh((fs::path(dir) / mesh_file).string(), nv, nt, &scene.mesh));
  if (const Status s = scene.Validate(); !s.ok()) {
    return ParseError(fmt::format("scene '{}': {}", dir, s.message()));
  }
  const std::string actual = HashToHex(scene.Hash());
  if (actual != hash_text) {
    return ParseError(fmt::format("scene file '{}': hash {} does not match the content (computed {}); the scene "
                                  "files are corrupt or were edited",
                                  json_path, hash_text, actual));
  }
  return scene;
}

}  // namespace airhunt::world
