#include "airhunt/world/obj_import.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <fstream>
#include <map>
#include <optional>
#include <nlohmann/json.hpp>
#include <sstream>

namespace airhunt::world {

std::string ObjImportOptions::Validate() const {
  if (!(scale > 0.0)) return fmt::format("scale = {} must be > 0", scale);
  if (!(max_altitude_margin_m > 1.0)) return fmt::format("max_altitude_margin_m = {} must be > 1", max_altitude_margin_m);
  return "";
}

void VisitFields(FieldVisitor& v, ObjImportOptions& o) {
  v.Field("scale", &o.scale, "coordinate scale factor");
  v.Field("y_up", &o.y_up, "the OBJ is y-up");
  v.Field("recentre", &o.recentre, "centre the xy bounding box on the origin");
  v.Field("max_altitude_margin_m", &o.max_altitude_margin_m, "flight ceiling above the highest vertex [m]");
}

namespace {

using nlohmann::json;

struct GroupLabel {
  Label label = 0;
  std::string colour;
  std::string type;
  SurfaceClass surface = SurfaceClass::kUnknown;
};

struct LabelTable {
  std::vector<std::pair<std::string, GroupLabel>> entries;  // name or prefix* -> label
  std::optional<GroupLabel> fallback;

  [[nodiscard]] const GroupLabel* Find(const std::string& name) const {
    for (const auto& [pattern, label] : entries) {
      if (!pattern.empty() && pattern.back() == '*') {
        if (name.compare(0, pattern.size() - 1, pattern, 0, pattern.size() - 1) == 0) return &label;
      } else if (pattern == name) {
        return &label;
      }
    }
    return fallback ? &*fallback : nullptr;
  }
};

Result<GroupLabel> ParseLabel(const std::string& file, const std::string& where, const json& v) {
  GroupLabel g;
  std::string name;
  if (v.is_string()) {
    name = v.get<std::string>();
  } else if (v.is_object() && v.contains("label") && v["label"].is_string()) {
    name = v["label"].get<std::string>();
    if (v.contains("colour")) g.colour = v["colour"].is_string() ? v["colour"].get<std::string>() : "";
    if (v.contains("type")) g.type = v["type"].is_string() ? v["type"].get<std::string>() : "";
    if (v.contains("surface")) {
      const auto s = v["surface"].is_string() ? SurfaceClassFromName(v["surface"].get<std::string>()) : std::nullopt;
      if (!s) return ParseError(fmt::format("label file '{}': {}: 'surface' must be a surface-class name", file, where));
      g.surface = *s;
    }
  } else {
    return ParseError(fmt::format("label file '{}': {} must be a label name or {{\"label\": ...}}, got {}", file, where,
                                  v.dump()));
  }
  if (const auto s = SurfaceClassFromName(name)) {
    g.label = LabelOf(*s);
  } else if (const auto c = CategoryFromName(name)) {
    g.label = LabelOfCategory(*c);
    if (g.colour.empty()) g.colour = std::string(CategoryInfoOf(*c).colours[0]);
    if (!ColourFromName(g.colour)) {
      return ParseError(fmt::format("label file '{}': {}: unknown colour '{}'", file, where, g.colour));
    }
  } else {
    return ParseError(fmt::format("label file '{}': {}: '{}' is neither a surface class nor a category", file, where, name));
  }
  return g;
}

Result<LabelTable> ReadLabels(const std::string& path) {
  std::ifstream in(path);
  if (!in) return NotFound(fmt::format("label file '{}' does not exist or cannot be read", path));
  json j;
  try {
    j = json::parse(in);
  } catch (const json::parse_error& e) {
    return ParseError(fmt::format("label file '{}': malformed JSON at byte {}: {}", path, e.byte, e.what()));
  }
  if (!j.is_object() || !j.contains("groups") || !j["groups"].is_object()) {
    return ParseError(fmt::format("label file '{}': needs an object 'groups'", path));
  }
  LabelTable t;
  for (const auto& [name, v] : j["groups"].items()) {
    auto g = ParseLabel(path, "group '" + name + "'", v);
    if (!g.ok()) return g.status();
    t.entries.emplace_back(name, *g);
  }
  if (j.contains("default") && !(j["default"].is_string() && j["default"].get<std::string>().empty())) {
    auto g = ParseLabel(path, "'default'", j["default"]);
    if (!g.ok()) return g.status();
    t.fallback = *g;
  }
  return t;
}

// Parses "12", "12/3", "12//4", "12/3/4" (1-based or negative) into a 0-based vertex index.
bool ParseIndex(std::string_view token, std::size_t vertex_count, std::uint32_t* out) {
  const auto slash = token.find('/');
  const std::string_view head = token.substr(0, slash);
  long long v = 0;
  const auto [ptr, ec] = std::from_chars(head.data(), head.data() + head.size(), v);
  if (ec != std::errc() || ptr != head.data() + head.size() || v == 0) return false;
  const long long idx = v > 0 ? v - 1 : static_cast<long long>(vertex_count) + v;
  if (idx < 0 || idx >= static_cast<long long>(vertex_count)) return false;
  *out = static_cast<std::uint32_t>(idx);
  return true;
}

}  // namespace

Result<Scene> ImportObjScene(const std::string& obj_path, const std::string& labels_path,
                             const ObjImportOptions& options) {
  if (const std::string why = options.Validate(); !why.empty()) return InvalidArgument("obj import options: " + why);
  auto labels = ReadLabels(labels_path);
  if (!labels.ok()) return labels.status();
  std::ifstream in(obj_path);
  if (!in) return NotFound(fmt::format("OBJ file '{}' does not exist or cannot be read", obj_path));

  Scene scene;
  scene.family = "external";
  scene.instance_labels.push_back(LabelOf(SurfaceClass::kUnknown));
  std::vector<Vec3f> verts;
  struct Group {
    GroupLabel label;
    std::uint32_t instance = kNoInstance;
    Aabb bounds;
    std::string name;
  };
  std::map<std::string, Group> groups;
  std::string group_name = "default", material;
  Group* current = nullptr;
  auto select = [&](int line) -> Status {
    const std::string key = group_name + "\x1f" + material;
    auto it = groups.find(key);
    if (it == groups.end()) {
      const GroupLabel* g = labels->Find(group_name);
      if (g == nullptr && !material.empty()) g = labels->Find(material);
      if (g == nullptr) {
        return ParseError(fmt::format("OBJ file '{}' line {}: group '{}' (material '{}') has no label in '{}' and there "
                                      "is no \"default\"",
                                      obj_path, line, group_name, material, labels_path));
      }
      Group grp;
      grp.label = *g;
      grp.name = group_name;
      const bool ground = !IsObjectLabel(g->label) && InfoOf(static_cast<SurfaceClass>(g->label)).is_ground &&
                          g->label != LabelOf(SurfaceClass::kRoof);
      if (!ground) grp.instance = scene.NewInstance(g->label);
      it = groups.emplace(key, grp).first;
    }
    current = &it->second;
    return Status::Ok();
  };
  std::string text;
  int line = 0;
  while (std::getline(in, text)) {
    ++line;
    std::istringstream ls(text);
    std::string tag;
    if (!(ls >> tag) || tag[0] == '#') continue;
    if (tag == "v") {
      double x, y, z;
      if (!(ls >> x >> y >> z)) {
        return ParseError(fmt::format("OBJ file '{}' line {}: 'v' needs three numbers: '{}'", obj_path, line, text));
      }
      if (options.y_up) {
        const double ny = -z, nz = y;
        y = ny;
        z = nz;
      }
      verts.emplace_back(static_cast<float>(x * options.scale), static_cast<float>(y * options.scale),
                         static_cast<float>(z * options.scale));
    } else if (tag == "o" || tag == "g") {
      std::string name;
      ls >> name;
      group_name = name.empty() ? "default" : name;
      current = nullptr;
    } else if (tag == "usemtl") {
      ls >> material;
      current = nullptr;
    } else if (tag == "f") {
      std::vector<std::uint32_t> idx;
      std::string tok;
      while (ls >> tok) {
        std::uint32_t i = 0;
        if (!ParseIndex(tok, verts.size(), &i)) {
          return ParseError(fmt::format("OBJ file '{}' line {}: bad vertex reference '{}' ({} vertices so far)", obj_path,
                                        line, tok, verts.size()));
        }
        idx.push_back(i);
      }
      if (idx.size() < 3) return ParseError(fmt::format("OBJ file '{}' line {}: a face needs 3 vertices", obj_path, line));
      if (current == nullptr) AIRHUNT_RETURN_IF_ERROR(select(line));
      const GroupLabel& g = current->label;
      Rgb rgb = IsObjectLabel(g.label) ? Colours()[static_cast<std::size_t>(*ColourFromName(g.colour))].rgb
                                       : InfoOf(static_cast<SurfaceClass>(g.label)).rgb;
      for (std::size_t k = 1; k + 1 < idx.size(); ++k) {
        scene.mesh.AddTriangle(idx[0], idx[k], idx[k + 1], g.label, current->instance, rgb);
      }
      for (auto i : idx) current->bounds.Extend(verts[i].cast<double>());
    }
  }
  if (scene.mesh.triangles.empty()) return ParseError(fmt::format("OBJ file '{}' has no faces", obj_path));
  Aabb all;
  for (const Vec3f& v : verts) all.Extend(v.cast<double>());
  const Vec3d shift = options.recentre ? Vec3d(-all.Center().x(), -all.Center().y(), 0.0) : Vec3d::Zero();
  for (Vec3f& v : verts) v += shift.cast<float>();
  scene.mesh.vertices = std::move(verts);
  scene.size_x_m = all.Size().x();
  scene.size_y_m = all.Size().y();
  scene.flight_volume.min_xy = all.min.head<2>() + shift.head<2>();
  scene.flight_volume.max_xy = all.max.head<2>() + shift.head<2>();
  scene.flight_volume.min_altitude_m = all.min.z() + 1.0;
  scene.flight_volume.max_altitude_m = all.max.z() + options.max_altitude_margin_m;
  for (auto& [key, grp] : groups) {
    if (!IsObjectLabel(grp.label.label) || grp.bounds.IsEmpty()) continue;
    SceneObject o;
    o.instance_id = grp.instance;
    o.category = CategoryOfLabel(grp.label.label);
    o.colour = grp.label.colour;
    o.type = grp.label.type;
    const Aabb b(grp.bounds.min + shift, grp.bounds.max + shift);
    o.p_W = Vec3d(b.Center().x(), b.Center().y(), b.min.z());
    o.size_m = b.Size();
    o.surface = grp.label.surface;
    scene.objects.push_back(std::move(o));
  }
  std::sort(scene.objects.begin(), scene.objects.end(),
            [](const SceneObject& a, const SceneObject& b) { return a.instance_id < b.instance_id; });
  AIRHUNT_RETURN_IF_ERROR(scene.Validate());
  return scene;
}

}  // namespace airhunt::world
