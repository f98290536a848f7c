#include "airhunt/world/obj_import.hpp"

#include <fmt/format.h>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "airhunt/core/input_file.hpp"
#include "airhunt/core/text.hpp"

namespace airhunt::world {

std::string ObjImportOptions::Validate() const {
  if (!(scale > 0.0)) return FieldError("scale", scale, "must be > 0");
  if (!(max_altitude_margin_m > 1.0)) return FieldError("max_altitude_margin_m", max_altitude_margin_m, "must be > 1");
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
  AIRHUNT_RETURN_IF_ERROR(CheckInputFile(path, "label file", kMaxTextFileBytes));
  std::ifstream in(path);
  if (!in) return NotFound(fmt::format("label file '{}' does not exist or cannot be read", path));
  json j;
  try {
    j = json::parse(in);
  } catch (const json::parse_error& e) {
    return ParseError(fmt::format("label file '{}': malformed JSON at byte {}: {}", path, e.byte, e.what()));
  } catch (const json::exception& e) {  // out_of_range: a number beyond a double (1e400)
    return ParseError(fmt::format("label file '{}': malformed JSON: {}", path, e.what()));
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

// Collects faces per labelled group and turns them into a Scene; shared by the OBJ reader and
// the Assimp importer so both give identical scenes for identical content.
class SceneAssembler {
 public:
  SceneAssembler(const LabelTable& labels, std::string labels_path)
      : labels_(&labels), labels_path_(std::move(labels_path)) {
    scene_.family = "external";
    scene_.instance_labels.push_back(LabelOf(SurfaceClass::kUnknown));
  }

  std::vector<Vec3f>& vertices() { return verts_; }

  // Makes (group, material) the group that following faces belong to. `where` names the place in
  // the input for the error message ("OBJ file 'x' line 7").
  Status Select(const std::string& group_name, const std::string& material, const std::string& where) {
    const std::string key = group_name + "\x1f" + material;
    auto it = groups_.find(key);
    if (it == groups_.end()) {
      const GroupLabel* g = labels_->Find(group_name);
      if (g == nullptr && !material.empty()) g = labels_->Find(material);
      if (g == nullptr) {
        return ParseError(fmt::format("{}: group '{}' (material '{}') has no label in '{}' and there is no \"default\"",
                                      where, group_name, material, labels_path_));
      }
      Group grp;
      grp.label = *g;
      const bool ground = !IsObjectLabel(g->label) && InfoOf(static_cast<SurfaceClass>(g->label)).is_ground &&
                          g->label != LabelOf(SurfaceClass::kRoof);
      if (!ground) grp.instance = scene_.NewInstance(g->label);
      it = groups_.emplace(key, grp).first;
    }
    current_ = &it->second;
    return Status::Ok();
  }
  [[nodiscard]] bool HasGroup() const { return current_ != nullptr; }
  void ClearGroup() { current_ = nullptr; }

  // A polygon (fanned into triangles) of the current group; indices must be valid.
  void AddFace(const std::vector<std::uint32_t>& idx) {
    const GroupLabel& g = current_->label;
    const Rgb rgb = IsObjectLabel(g.label) ? Colours()[static_cast<std::size_t>(*ColourFromName(g.colour))].rgb
                                           : InfoOf(static_cast<SurfaceClass>(g.label)).rgb;
    for (std::size_t k = 1; k + 1 < idx.size(); ++k) {
      scene_.mesh.AddTriangle(idx[0], idx[k], idx[k + 1], g.label, current_->instance, rgb);
    }
    for (auto i : idx) current_->bounds.Extend(verts_[i].cast<double>());
  }

  Result<Scene> Finish(const std::string& source, const ObjImportOptions& options) {
    if (scene_.mesh.triangles.empty()) return ParseError(fmt::format("{} has no faces", source));
    Aabb all;
    for (const Vec3f& v : verts_) all.Extend(v.cast<double>());
    const Vec3d shift = options.recentre ? Vec3d(-all.Center().x(), -all.Center().y(), 0.0) : Vec3d::Zero();
    for (Vec3f& v : verts_) v += shift.cast<float>();
    scene_.mesh.vertices = std::move(verts_);
    scene_.size_x_m = all.Size().x();
    scene_.size_y_m = all.Size().y();
    scene_.flight_volume.min_xy = all.min.head<2>() + shift.head<2>();
    scene_.flight_volume.max_xy = all.max.head<2>() + shift.head<2>();
    scene_.flight_volume.min_altitude_m = all.min.z() + 1.0;
    scene_.flight_volume.max_altitude_m = all.max.z() + options.max_altitude_margin_m;
    for (auto& [key, grp] : groups_) {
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
      scene_.objects.push_back(std::move(o));
    }
    std::sort(scene_.objects.begin(), scene_.objects.end(),
              [](const SceneObject& a, const SceneObject& b) { return a.instance_id < b.instance_id; });
    AIRHUNT_RETURN_IF_ERROR(scene_.Validate());
    return std::move(scene_);
  }

 private:
  struct Group {
    GroupLabel label;
    std::uint32_t instance = kNoInstance;
    Aabb bounds;
  };
  const LabelTable* labels_;
  std::string labels_path_;
  Scene scene_;
  std::vector<Vec3f> verts_;
  std::map<std::string, Group> groups_;
  Group* current_ = nullptr;
};

Vec3f ToSceneFrame(double x, double y, double z, const ObjImportOptions& options) {
  if (options.y_up) {
    const double ny = -z, nz = y;
    y = ny;
    z = nz;
  }
  return Vec3f(static_cast<float>(x * options.scale), static_cast<float>(y * options.scale),
               static_cast<float>(z * options.scale));
}

// Walks the Assimp node tree, adding each mesh under its node's name (or the mesh's own name)
// with its world transform applied.
Status AddAssimpNode(const aiScene& ai, const aiNode& node, const aiMatrix4x4& parent, const std::string& source,
                     const ObjImportOptions& options, SceneAssembler* out) {
  const aiMatrix4x4 transform = parent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *ai.mMeshes[node.mMeshes[m]];
    std::string group = mesh.mName.length > 0 ? mesh.mName.C_Str() : "";
    if (node.mName.length > 0) group = node.mName.C_Str();
    if (group.empty()) group = "default";
    std::string material;
    if (mesh.mMaterialIndex < ai.mNumMaterials) {
      aiString name;
      if (ai.mMaterials[mesh.mMaterialIndex]->Get(AI_MATKEY_NAME, name) == AI_SUCCESS) material = name.C_Str();
    }
    out->ClearGroup();
    AIRHUNT_RETURN_IF_ERROR(out->Select(group, material, fmt::format("mesh file '{}' mesh '{}'", source, group)));
    std::vector<Vec3f>& verts = out->vertices();
    const auto base = static_cast<std::uint32_t>(verts.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = transform * mesh.mVertices[v];
      verts.push_back(ToSceneFrame(p.x, p.y, p.z, options));
    }
    std::vector<std::uint32_t> idx;
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices < 3) continue;  // points and lines carry no surface
      idx.clear();
      for (unsigned k = 0; k < face.mNumIndices; ++k) {
        if (face.mIndices[k] >= mesh.mNumVertices) {
          return ParseError(fmt::format("mesh file '{}' mesh '{}' face {}: vertex index {} out of range ({} vertices)",
                                        source, group, f, face.mIndices[k], mesh.mNumVertices));
        }
        idx.push_back(base + face.mIndices[k]);
      }
      out->AddFace(idx);
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) {
    AIRHUNT_RETURN_IF_ERROR(AddAssimpNode(ai, *node.mChildren[c], transform, source, options, out));
  }
  return Status::Ok();
}

// Every face index names a vertex of its mesh. Checked before any post-processing: Assimp's PLY
// reader keeps an index past the vertex count (a negative "2-3" too), and JoinIdenticalVertices
// then read out of bounds (SEGV, found by fuzzing, issue 23).
Status CheckFaceIndices(const aiScene& ai, const std::string& source) {
  for (unsigned m = 0; m < ai.mNumMeshes; ++m) {
    const aiMesh& mesh = *ai.mMeshes[m];
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      for (unsigned k = 0; k < face.mNumIndices; ++k) {
        if (face.mIndices[k] >= mesh.mNumVertices) {
          return ParseError(fmt::format("mesh file '{}' mesh {} face {}: vertex index {} out of range ({} vertices)",
                                        source, m, f, face.mIndices[k], mesh.mNumVertices));
        }
      }
    }
  }
  return Status::Ok();
}

// The fewest bytes a PLY scalar or list-count of `type` takes in a binary body; 0 for an unknown type.
std::uint64_t PlyTypeBytes(std::string_view type) {
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
  if (type == "int" || type == "uint" || type == "float" || type == "int32" || type == "uint32" ||
      type == "float32") {
    return 4;
  }
  if (type == "double" || type == "float64") return 8;
  return 0;
}

}  // namespace

Status CheckPlyHeader(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const std::uint64_t file_size = fs::file_size(path, ec);
  if (ec) return IoError(fmt::format("mesh file '{}': cannot read its size: {}", path, ec.message()));
  std::ifstream in(path, std::ios::binary);
  if (!in) return NotFound(fmt::format("mesh file '{}' does not exist or cannot be read", path));
  // A header longer than this is not a mesh header (Assimp would read it all first).
  constexpr std::size_t kMaxHeaderBytes = 1 << 16;
  std::string line;
  std::uint64_t header_bytes = 0;
  int line_no = 0;
  auto next_line = [&]() -> bool {
    line.clear();
    char c = 0;
    while (header_bytes < kMaxHeaderBytes && in.get(c)) {
      ++header_bytes;
      if (c == '\n') break;
      line.push_back(c);
    }
    if (!line.empty() && line.back() == '\r') line.pop_back();
    ++line_no;
    return c == '\n';
  };
  // Assimp's line reader (IOStreamBuffer::getNextLine) skips the rest of a line that starts with
  // a line end (\r, \n, \0 or \f) and takes the magic from the next line, so "\nply" is PLY to it
  // (found by fuzzing, issue 23: "\nply\nformat ascii 2.0\nelement vertex" passed here as "not
  // PLY", and Assimp hung on the element without a count). The magic is looked for where Assimp
  // looks.
  if (const int first = in.peek(); first == '\r' || first == '\n' || first == '\0' || first == '\f') next_line();
  next_line();
  const auto error = [&](const std::string& what) {
    return ParseError(fmt::format("PLY file '{}' line {}: {}", path, line_no, what));
  };
  const auto lower = [](std::string_view text) {
    std::string out(text);
    for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
  };
  // Assimp's PLY reader takes any file whose first three bytes are "ply" in any case, so such a
  // file is a PLY file here too (found by fuzzing, issue 23: "ply" and garbage on the first line
  // passed as "not PLY", and Assimp then read the vertex count 1e15 unchecked: a hang).
  if (lower(std::string_view(line).substr(0, 3)) != "ply") return Status::Ok();  // not PLY: Assimp decides
  std::string magic = line;
  while (!magic.empty() && std::isspace(static_cast<unsigned char>(magic.back())) != 0) magic.pop_back();
  if (lower(magic) != "ply") {
    return error(fmt::format("the first line must be 'ply', not '{}'", RepairUtf8(magic.substr(0, 40))));
  }
  struct Property {
    bool list = false;
    bool integer = false;  // the values' type (a list's count is always an integer)
  };
  struct Element {
    std::string name;
    std::uint64_t count = 0;
    std::uint64_t min_bytes = 0;  // per entry
    int line = 0;
    std::vector<Property> properties;
  };
  std::vector<Element> elements;
  bool ascii = false;
  bool ended = false;
  while (!ended) {
    if (!next_line()) {
      return ParseError(fmt::format("PLY file '{}': no 'end_header' line in its first {} bytes", path,
                                    std::min<std::uint64_t>(header_bytes, kMaxHeaderBytes)));
    }
    // Assimp splits header lines at \r, \n, \0 and \f and words at spaces and tabs only, this
    // check at \n and at any whitespace: a control character inside a line made the two read
    // different headers (found by fuzzing, issue 23: "end_header\v0 0 0" ended the header here but
    // not for Assimp, which then hung in the body). No PLY header has one.
    for (const char c : line) {
      if (static_cast<unsigned char>(c) < 0x20 && c != '\t') {
        return error(fmt::format("control character 0x{:02x} in a header line", static_cast<unsigned char>(c)));
      }
    }
    std::istringstream ls(line);
    std::string word;
    ls >> word;
    if (word == "format") {
      std::string format;
      ls >> format;
      ascii = format == "ascii";
    } else if (word == "element") {
      Element e;
      std::string count_text;
      ls >> e.name >> count_text;
      const auto [ptr, err] = std::from_chars(count_text.data(), count_text.data() + count_text.size(), e.count);
      if (err != std::errc() || ptr != count_text.data() + count_text.size()) {
        return error(fmt::format("element '{}' count '{}' is not a non-negative integer", e.name, count_text));
      }
      e.line = line_no;
      elements.push_back(std::move(e));
    } else if (word == "property") {
      if (elements.empty()) return error("a property before any element");
      std::string type;
      ls >> type;
      Property prop;
      std::string value_type = type;
      if (type == "list") {
        prop.list = true;
        ls >> type >> value_type;  // the count's type: an empty list still stores its count
        if (PlyTypeBytes(value_type) == 0) return error(fmt::format("unknown property type '{}'", value_type));
      }
      const std::uint64_t bytes = PlyTypeBytes(type);
      if (bytes == 0) return error(fmt::format("unknown property type '{}'", type));
      prop.integer = value_type.find("float") == std::string::npos && value_type != "double";
      elements.back().properties.push_back(prop);
      // ASCII: at least one digit and one separator per value.
      elements.back().min_bytes += ascii ? 2 : bytes;
    } else if (word == "end_header") {
      ended = true;
    } else if (word != "comment" && word != "obj_info" && !word.empty()) {
      // Found by fuzzing (issue 23): Assimp mis-reads a header with a garbled line and then
      // aborts in an internal assertion (exit 134). The PLY header has no other keywords.
      return error(fmt::format("unknown header keyword '{}' (expected format, element, property, comment, "
                               "obj_info or end_header)",
                               word));
    }
  }
  const std::uint64_t body = file_size > header_bytes ? file_size - header_bytes : 0;
  std::uint64_t needed = 0;
  for (const Element& e : elements) {
    const std::uint64_t per = std::max<std::uint64_t>(e.min_bytes, 1);
    // Compared by division: count * per may not fit in 64 bits.
    if (e.count > (body - std::min(body, needed)) / per) {
      return ParseError(fmt::format("PLY file '{}' line {}: element '{}' declares {} entries of at least {} bytes each, "
                                    "but the file holds only {} bytes after its header (truncated or corrupt)",
                                    path, e.line, e.name, e.count, per, body));
    }
    needed += e.count * per;
  }
  if (!ascii) return Status::Ok();
  // An ASCII body: one entry per line, one number per property (a list: its count, then that
  // many numbers), nothing else. Assimp's reader trusts the body: a list shorter than its count,
  // words that are not numbers and control characters inside entries corrupted its heap (found
  // by fuzzing, issue 23: ASan reported the damage inside libassimp).
  std::string entry;
  std::vector<std::string_view> words;
  for (const Element& e : elements) {
    for (std::uint64_t n = 0; n < e.count; ++n) {
      if (!std::getline(in, entry)) {
        return ParseError(fmt::format("PLY file '{}': the body ends before element '{}' entry {} of {}", path, e.name,
                                      n + 1, e.count));
      }
      ++line_no;
      if (!entry.empty() && entry.back() == '\r') entry.pop_back();
      words.clear();
      for (std::size_t i = 0; i < entry.size();) {
        const char c = entry[i];
        if (c == ' ' || c == '\t') {
          ++i;
          continue;
        }
        if (static_cast<unsigned char>(c) < 0x20) {
          return error(fmt::format("control character 0x{:02x} in element '{}' entry {}", static_cast<unsigned char>(c),
                                   e.name, n + 1));
        }
        std::size_t end = i;
        while (end < entry.size() && static_cast<unsigned char>(entry[end]) > 0x20) ++end;
        words.push_back(std::string_view(entry).substr(i, end - i));
        i = end;
      }
      std::size_t w = 0;
      const auto bad = [&](std::string_view what) {
        return error(fmt::format("element '{}' entry {}: {}", e.name, n + 1, what));
      };
      for (const Property& prop : e.properties) {
        std::uint64_t values = 1;
        if (prop.list) {
          if (w >= words.size()) return bad("fewer numbers than its properties");
          const std::string_view word = words[w++];
          const auto [ptr, err] = std::from_chars(word.data(), word.data() + word.size(), values);
          if (err != std::errc() || ptr != word.data() + word.size()) {
            return bad(fmt::format("list count '{}' is not a non-negative integer", RepairUtf8(std::string(word.substr(0, 40)))));
          }
        }
        for (std::uint64_t k = 0; k < values; ++k) {
          if (w >= words.size()) return bad("fewer numbers than its properties");
          const std::string_view word = words[w++];
          bool number = false;
          if (prop.integer) {
            std::int64_t v = 0;
            const auto [ptr, err] = std::from_chars(word.data(), word.data() + word.size(), v);
            number = err == std::errc() && ptr == word.data() + word.size();
          } else {
            double v = 0.0;
            const auto [ptr, err] = std::from_chars(word.data(), word.data() + word.size(), v);
            number = err == std::errc() && ptr == word.data() + word.size() && std::isfinite(v);
          }
          if (!number) {
            return bad(fmt::format("'{}' is not {}", RepairUtf8(std::string(word.substr(0, 40))),
                                   prop.integer ? "an integer" : "a finite number"));
          }
        }
      }
      if (w != words.size()) return bad("more numbers than its properties");
    }
  }
  return Status::Ok();
}

Result<Scene> ImportObjScene(const std::string& obj_path, const std::string& labels_path,
                             const ObjImportOptions& options) {
  if (const std::string why = options.Validate(); !why.empty()) return InvalidArgument("obj import options: " + why);
  auto labels = ReadLabels(labels_path);
  if (!labels.ok()) return labels.status();
  AIRHUNT_RETURN_IF_ERROR(CheckInputFile(obj_path, "OBJ file", kMaxMeshFileBytes));
  std::ifstream in(obj_path);
  if (!in) return NotFound(fmt::format("OBJ file '{}' does not exist or cannot be read", obj_path));

  SceneAssembler assembler(*labels, labels_path);
  std::vector<Vec3f>& verts = assembler.vertices();
  std::string group_name = "default", material;
  // Lines are read into a buffer of kMaxObjLineBytes (issue 23: std::getline holds a line of
  // any length, so one 300 MB line would take the memory of several copies of it).
  std::vector<char> buffer(kMaxObjLineBytes + 1);
  std::string text;
  int line = 0;
  while (true) {
    in.getline(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    if (in.fail() && !in.eof()) {
      if (in.gcount() < static_cast<std::streamsize>(kMaxObjLineBytes)) {
        return IoError(fmt::format("OBJ file '{}' line {}: read error", obj_path, line + 1));
      }
      return ParseError(fmt::format("OBJ file '{}' line {}: longer than {} bytes (an OBJ line is a few dozen); the file "
                                    "is corrupt or not an OBJ file",
                                    obj_path, line + 1, kMaxObjLineBytes));
    }
    if (in.bad()) return IoError(fmt::format("OBJ file '{}' line {}: read error", obj_path, line + 1));
    if (in.gcount() == 0 && in.eof()) break;
    // gcount counts the '\n' too, unless the last line ended at the end of the file.
    text.assign(buffer.data(), static_cast<std::size_t>(in.gcount()) - (in.eof() ? 0 : 1));
    ++line;
    std::istringstream ls(text);
    std::string tag;
    if (!(ls >> tag) || tag[0] == '#') continue;
    if (tag == "v") {
      double x, y, z;
      if (!(ls >> x >> y >> z)) {
        return ParseError(fmt::format("OBJ file '{}' line {}: 'v' needs three numbers: '{}'", obj_path, line,
                                      text.size() > 80 ? text.substr(0, 80) + "..." : text));
      }
      verts.push_back(ToSceneFrame(x, y, z, options));
    } else if (tag == "o" || tag == "g") {
      std::string name;
      ls >> name;
      group_name = name.empty() ? "default" : name;
      assembler.ClearGroup();
    } else if (tag == "usemtl") {
      ls >> material;
      assembler.ClearGroup();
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
      if (!assembler.HasGroup()) {
        AIRHUNT_RETURN_IF_ERROR(assembler.Select(group_name, material, fmt::format("OBJ file '{}' line {}", obj_path, line)));
      }
      assembler.AddFace(idx);
    }
  }
  return assembler.Finish(fmt::format("OBJ file '{}'", obj_path), options);
}

Result<Scene> ImportMeshScene(const std::string& mesh_path, const std::string& labels_path,
                              const ObjImportOptions& options) {
  std::string ext = mesh_path.size() >= 4 ? mesh_path.substr(mesh_path.size() - 4) : "";
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  // OBJ keeps its own reader: it reports errors with line numbers, which Assimp does not.
  if (ext == ".obj") return ImportObjScene(mesh_path, labels_path, options);
  if (const std::string why = options.Validate(); !why.empty()) return InvalidArgument("mesh import options: " + why);
  auto labels = ReadLabels(labels_path);
  if (!labels.ok()) return labels.status();
  AIRHUNT_RETURN_IF_ERROR(CheckInputFile(mesh_path, "mesh file", kMaxMeshFileBytes));
  // Assimp reserves what a PLY header declares before reading the body: 1e11 vertices in a
  // 100-byte file grew past 3.9 GB. The counts are checked against the file's size first.
  AIRHUNT_RETURN_IF_ERROR(CheckPlyHeader(mesh_path));
  Assimp::Importer importer;
  // Join identical vertices; no other post-processing, so the geometry stays as authored.
  // Polygons are split by SceneAssembler::AddFace as OBJ faces are: Assimp's own triangulation
  // aborted in an assertion on a malformed face list (found by fuzzing, issue 23). The join runs
  // only after the face indices are checked (CheckFaceIndices).
  const aiScene* ai = importer.ReadFile(mesh_path, 0);
  if (ai != nullptr && ai->mRootNode != nullptr && (ai->mFlags & AI_SCENE_FLAGS_INCOMPLETE) == 0) {
    AIRHUNT_RETURN_IF_ERROR(CheckFaceIndices(*ai, mesh_path));
    ai = importer.ApplyPostProcessing(aiProcess_JoinIdenticalVertices);
  }
  if (ai == nullptr || ai->mRootNode == nullptr || (ai->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0) {
    return ParseError(fmt::format("mesh file '{}' could not be read: {}", mesh_path, importer.GetErrorString()));
  }
  SceneAssembler assembler(*labels, labels_path);
  AIRHUNT_RETURN_IF_ERROR(AddAssimpNode(*ai, *ai->mRootNode, aiMatrix4x4(), mesh_path, options, &assembler));
  return assembler.Finish(fmt::format("mesh file '{}'", mesh_path), options);
}

}  // namespace airhunt::world
