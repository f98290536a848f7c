#include "airhunt/world/scene.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstring>
#include <unordered_set>

#include "airhunt/core/rng.hpp"

namespace airhunt::world {

void Mesh::AddTriangle(std::uint32_t a, std::uint32_t b, std::uint32_t c, Label label, std::uint32_t instance,
                       const Rgb& rgb) {
  triangles.push_back({a, b, c});
  labels.push_back(label);
  instances.push_back(instance);
  colours.push_back(rgb);
}

const char* DistractorKindName(DistractorKind kind) {
  switch (kind) {
    case DistractorKind::kNone: return "none";
    case DistractorKind::kOtherColour: return "other_colour";
    case DistractorKind::kOtherType: return "other_type";
    case DistractorKind::kLookAlike: return "look_alike";
  }
  return "none";
}

Aabb SceneObject::Bounds() const {
  const double c = std::abs(std::cos(yaw_rad)), s = std::abs(std::sin(yaw_rad));
  const double hx = 0.5 * (c * size_m.x() + s * size_m.y());
  const double hy = 0.5 * (s * size_m.x() + c * size_m.y());
  return {Vec3d(p_W.x() - hx, p_W.y() - hy, p_W.z()), Vec3d(p_W.x() + hx, p_W.y() + hy, p_W.z() + size_m.z())};
}

std::string SceneObject::Describe() const {
  return fmt::format("{}{}{} {} on {}", colour, type.empty() ? "" : " ", type, CategoryInfoOf(category).name,
                     NameOf(surface));
}

std::uint32_t Scene::NewInstance(Label label) {
  if (instance_labels.empty()) instance_labels.push_back(LabelOf(SurfaceClass::kUnknown));
  instance_labels.push_back(label);
  return static_cast<std::uint32_t>(instance_labels.size() - 1);
}

const SceneObject* Scene::FindObject(std::uint32_t instance_id) const {
  for (const SceneObject& o : objects) {
    if (o.instance_id == instance_id) return &o;
  }
  return nullptr;
}

std::vector<int> Scene::CountPerCategory() const {
  std::vector<int> counts(static_cast<std::size_t>(CategoryCount()), 0);
  for (const SceneObject& o : objects) {
    if (o.category >= 0 && o.category < CategoryCount()) ++counts[static_cast<std::size_t>(o.category)];
  }
  return counts;
}

int Scene::CountInstances(Label label) const {
  int n = 0;
  for (std::size_t i = 1; i < instance_labels.size(); ++i) n += instance_labels[i] == label ? 1 : 0;
  return n;
}

namespace {

// Order-sensitive 64-bit hash: FNV-1a over bytes, finalised by SplitMix64. Values are fed in a
// fixed little-endian byte order so the result does not depend on struct padding.
class Hasher {
 public:
  void Bytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) {
      h_ ^= p[i];
      h_ *= 0x100000001B3ULL;
    }
  }
  void U64(std::uint64_t v) {
    unsigned char b[8];
    for (int i = 0; i < 8; ++i) b[i] = static_cast<unsigned char>(v >> (8 * i));
    Bytes(b, 8);
  }
  void F32(float f) {
    if (f == 0.0f) f = 0.0f;  // -0 and +0 hash alike
    std::uint32_t u;
    std::memcpy(&u, &f, 4);
    U64(u);
  }
  void F64(double d) {
    if (d == 0.0) d = 0.0;
    std::uint64_t u;
    std::memcpy(&u, &d, 8);
    U64(u);
  }
  void Str(const std::string& s) {
    U64(s.size());
    Bytes(s.data(), s.size());
  }
  [[nodiscard]] std::uint64_t Final() const { return SplitMix64(h_); }

 private:
  std::uint64_t h_ = 0xCBF29CE484222325ULL;
};

}  // namespace

std::uint64_t Scene::Hash() const {
  Hasher h;
  h.Str(family);
  h.U64(seed);
  h.F64(size_x_m);
  h.F64(size_y_m);
  h.F64(flight_volume.min_xy.x());
  h.F64(flight_volume.min_xy.y());
  h.F64(flight_volume.max_xy.x());
  h.F64(flight_volume.max_xy.y());
  h.F64(flight_volume.min_altitude_m);
  h.F64(flight_volume.max_altitude_m);
  h.U64(mesh.vertices.size());
  for (const Vec3f& v : mesh.vertices) {
    h.F32(v.x());
    h.F32(v.y());
    h.F32(v.z());
  }
  h.U64(mesh.triangles.size());
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const Triangle& t = mesh.triangles[i];
    h.U64(t[0] | (static_cast<std::uint64_t>(t[1]) << 32));
    h.U64(t[2] | (static_cast<std::uint64_t>(mesh.labels[i]) << 32));
    h.U64(mesh.instances[i] | (static_cast<std::uint64_t>(mesh.colours[i][0]) << 32) |
          (static_cast<std::uint64_t>(mesh.colours[i][1]) << 40) |
          (static_cast<std::uint64_t>(mesh.colours[i][2]) << 48));
  }
  h.U64(instance_labels.size());
  for (Label l : instance_labels) h.U64(l);
  h.U64(objects.size());
  for (const SceneObject& o : objects) {
    h.U64(o.instance_id);
    h.U64(static_cast<std::uint64_t>(o.category));
    h.Str(o.colour);
    h.Str(o.type);
    for (int k = 0; k < 3; ++k) h.F64(o.p_W[k]);
    h.F64(o.yaw_rad);
    for (int k = 0; k < 3; ++k) h.F64(o.size_m[k]);
    h.U64(static_cast<std::uint64_t>(o.surface));
    h.U64(o.distractor_of);
    h.U64(static_cast<std::uint64_t>(o.distractor_kind));
  }
  return h.Final();
}

Status Scene::Validate() const {
  const std::size_t nt = mesh.triangles.size();
  if (mesh.labels.size() != nt || mesh.instances.size() != nt || mesh.colours.size() != nt) {
    return InvalidArgument(fmt::format("mesh has {} triangles but {} labels, {} instance ids, {} colours", nt,
                                       mesh.labels.size(), mesh.instances.size(), mesh.colours.size()));
  }
  const std::size_t nv = mesh.vertices.size();
  for (std::size_t i = 0; i < nt; ++i) {
    for (std::uint32_t v : mesh.triangles[i]) {
      if (v >= nv) return InvalidArgument(fmt::format("triangle {} uses vertex {} of {}", i, v, nv));
    }
    const Label l = mesh.labels[i];
    const bool known = IsObjectLabel(l) ? CategoryOfLabel(l) < CategoryCount() : l < kSurfaceClassCount;
    if (!known) return InvalidArgument(fmt::format("triangle {} has unknown label {}", i, l));
    if (mesh.instances[i] >= std::max<std::size_t>(instance_labels.size(), 1)) {
      return InvalidArgument(fmt::format("triangle {} has instance id {} but only {} instances exist", i,
                                         mesh.instances[i], instance_labels.size()));
    }
  }
  for (std::size_t i = 0; i < nv; ++i) {
    if (!mesh.vertices[i].allFinite()) return InvalidArgument(fmt::format("vertex {} is not finite", i));
  }
  std::unordered_set<std::uint32_t> seen;
  for (const SceneObject& o : objects) {
    if (o.category < 0 || o.category >= CategoryCount()) {
      return InvalidArgument(fmt::format("object {} has unknown category index {}", o.instance_id, o.category));
    }
    if (o.instance_id == kNoInstance || o.instance_id >= instance_labels.size()) {
      return InvalidArgument(fmt::format("object '{}' has invalid instance id {}", o.Describe(), o.instance_id));
    }
    if (!seen.insert(o.instance_id).second) {
      return InvalidArgument(fmt::format("instance id {} is used by two objects", o.instance_id));
    }
    if (!ColourFromName(o.colour)) {
      return InvalidArgument(fmt::format("object {} has unknown colour '{}'", o.instance_id, o.colour));
    }
  }
  if (!(flight_volume.max_altitude_m > flight_volume.min_altitude_m)) {
    return InvalidArgument(fmt::format("flight volume altitude band [{}, {}] is empty",
                                       flight_volume.min_altitude_m, flight_volume.max_altitude_m));
  }
  return Status::Ok();
}

std::string HashToHex(std::uint64_t hash) { return fmt::format("{:016x}", hash); }

}  // namespace airhunt::world
