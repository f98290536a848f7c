#include "airhunt/world/ray_caster.hpp"

#include <embree3/rtcore.h>
#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace airhunt::world {

void VisitFields(FieldVisitor& v, RayCasterOptions& o) {
  v.Field("embree_config", &o.embree_config, "Embree device configuration string");
  v.Field("robust", &o.robust, "Embree robust (watertight) traversal");
}

struct RayCaster::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<Vec3f> vertices;
  std::vector<Triangle> triangles;
  std::vector<Label> labels;
  std::vector<std::uint32_t> instances;
  std::vector<Rgb> colours;
  double build_s = 0.0;

  ~Impl() {
    if (scene != nullptr) rtcReleaseScene(scene);
    if (device != nullptr) rtcReleaseDevice(device);
  }

  void FillHit(std::uint32_t prim, float t, const Vec3f& org, const Vec3f& dir, RayHit* out) const {
    out->hit = true;
    out->distance_m = t;
    out->point_W = org + t * dir;
    out->triangle = prim;
    out->label = labels[prim];
    out->instance = instances[prim];
    const Triangle& tri = triangles[prim];
    Vec3f n = (vertices[tri[1]] - vertices[tri[0]]).cross(vertices[tri[2]] - vertices[tri[0]]);
    const float len = n.norm();
    n = len > 0.0f ? Vec3f(n / len) : Vec3f::UnitZ();
    if (n.dot(dir) > 0.0f) n = -n;
    out->normal_W = n;
  }
};

namespace {

struct PointQueryState {
  const RayCaster::Impl* impl;
  ClosestPoint best;
};

bool PointQueryCallback(RTCPointQueryFunctionArguments* args) {
  auto* state = static_cast<PointQueryState*>(args->userPtr);
  const auto* impl = state->impl;
  const std::uint32_t prim = args->primID;
  const Triangle& t = impl->triangles[prim];
  const Vec3f p(args->query->x, args->query->y, args->query->z);
  const Vec3f q = ClosestPointOnTriangle(p, impl->vertices[t[0]], impl->vertices[t[1]], impl->vertices[t[2]]);
  const float d = (q - p).norm();
  if (d < args->query->radius && d < state->best.distance_m) {
    state->best.distance_m = d;
    state->best.point_W = q;
    state->best.triangle = prim;
    state->best.label = impl->labels[prim];
    state->best.instance = impl->instances[prim];
    args->query->radius = d;  // shrink the search
    return true;
  }
  return false;
}

}  // namespace

Vec3f ClosestPointOnTriangle(const Vec3f& p, const Vec3f& a, const Vec3f& b, const Vec3f& c) {
  const Vec3f ab = b - a, ac = c - a, ap = p - a;
  const float d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0f && d2 <= 0.0f) return a;
  const Vec3f bp = p - b;
  const float d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0f && d4 <= d3) return b;
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0f && d1 >= 0.0f && d3 <= 0.0f) return a + (d1 / (d1 - d3)) * ab;
  const Vec3f cp = p - c;
  const float d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0f && d5 <= d6) return c;
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0f && d2 >= 0.0f && d6 <= 0.0f) return a + (d2 / (d2 - d6)) * ac;
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0.0f && (d4 - d3) >= 0.0f && (d5 - d6) >= 0.0f) {
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  }
  const float denom = 1.0f / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

RayCaster::RayCaster(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RayCaster::~RayCaster() = default;

Result<std::unique_ptr<RayCaster>> RayCaster::Create(const Scene& scene, const RayCasterOptions& options,
                                                     const Clock* clock) {
  AIRHUNT_RETURN_IF_ERROR(scene.Validate());
  const double t0 = clock != nullptr ? clock->NowSeconds() : 0.0;
  auto impl = std::make_unique<Impl>();
  impl->device = rtcNewDevice(options.embree_config.c_str());
  if (impl->device == nullptr) {
    return Internal(fmt::format("Embree device creation failed (config '{}'): error {}", options.embree_config,
                                static_cast<int>(rtcGetDeviceError(nullptr))));
  }
  // Errors are read with rtcGetDeviceError after the build (no callback: queries run on many
  // threads and the build is the only place an error is expected).
  impl->vertices = scene.mesh.vertices;
  impl->triangles = scene.mesh.triangles;
  impl->labels = scene.mesh.labels;
  impl->instances = scene.mesh.instances;
  impl->colours = scene.mesh.colours;

  impl->scene = rtcNewScene(impl->device);
  rtcSetSceneFlags(impl->scene, options.robust ? RTC_SCENE_FLAG_ROBUST : RTC_SCENE_FLAG_NONE);
  rtcSetSceneBuildQuality(impl->scene, RTC_BUILD_QUALITY_MEDIUM);
  if (!impl->triangles.empty()) {
    RTCGeometry geom = rtcNewGeometry(impl->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    // Embree reads up to 16 bytes past the last vertex with SSE loads: pad by one vertex.
    auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                           3 * sizeof(float), impl->vertices.size() + 1));
    for (std::size_t i = 0; i < impl->vertices.size(); ++i) {
      vb[3 * i] = impl->vertices[i].x();
      vb[3 * i + 1] = impl->vertices[i].y();
      vb[3 * i + 2] = impl->vertices[i].z();
    }
    vb[3 * impl->vertices.size()] = vb[3 * impl->vertices.size() + 1] = vb[3 * impl->vertices.size() + 2] = 0.0f;
    auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                              3 * sizeof(unsigned), impl->triangles.size()));
    std::memcpy(ib, impl->triangles.data(), impl->triangles.size() * 3 * sizeof(unsigned));
    rtcCommitGeometry(geom);
    rtcAttachGeometry(impl->scene, geom);
    rtcReleaseGeometry(geom);
  }
  rtcCommitScene(impl->scene);
  if (const RTCError err = rtcGetDeviceError(impl->device); err != RTC_ERROR_NONE) {
    return Internal(fmt::format("Embree scene build failed with error {}", static_cast<int>(err)));
  }
  impl->build_s = clock != nullptr ? clock->NowSeconds() - t0 : 0.0;
  return std::unique_ptr<RayCaster>(new RayCaster(std::move(impl)));
}

RayHit RayCaster::Cast(const Ray& ray) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  rh.ray.org_x = ray.origin_W.x();
  rh.ray.org_y = ray.origin_W.y();
  rh.ray.org_z = ray.origin_W.z();
  rh.ray.dir_x = ray.direction_W.x();
  rh.ray.dir_y = ray.direction_W.y();
  rh.ray.dir_z = ray.direction_W.z();
  rh.ray.tnear = ray.t_min_m;
  rh.ray.tfar = ray.t_max_m;
  rh.ray.time = 0.0f;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &ctx, &rh);
  RayHit out;
  if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
    impl_->FillHit(rh.hit.primID, rh.ray.tfar, ray.origin_W, ray.direction_W, &out);
  }
  return out;
}

void RayCaster::CastMany(std::span<const Ray> rays, std::span<RayHit> hits, bool coherent) const {
  if (rays.size() != hits.size()) {
    throw std::invalid_argument(fmt::format("CastMany: {} rays but {} hit slots", rays.size(), hits.size()));
  }
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  alignas(64) RTCRayHit16 rh;
  alignas(64) int valid[16];
  for (std::size_t base = 0; base < rays.size(); base += 16) {
    const std::size_t n = std::min<std::size_t>(16, rays.size() - base);
    for (std::size_t k = 0; k < 16; ++k) {
      // Lanes past the last ray are masked off but still hold a copy of a real ray: Embree's
      // coherent 8-wide kernels (AVX2) assert on what the masked lanes of a half-packet hold, and
      // uninitialised stack floats there aborted RasterizeWorld on such machines.
      valid[k] = k < n ? -1 : 0;
      const Ray& r = rays[base + (k < n ? k : 0)];
      rh.ray.org_x[k] = r.origin_W.x();
      rh.ray.org_y[k] = r.origin_W.y();
      rh.ray.org_z[k] = r.origin_W.z();
      rh.ray.dir_x[k] = r.direction_W.x();
      rh.ray.dir_y[k] = r.direction_W.y();
      rh.ray.dir_z[k] = r.direction_W.z();
      rh.ray.tnear[k] = r.t_min_m;
      rh.ray.tfar[k] = r.t_max_m;
      rh.ray.time[k] = 0.0f;
      rh.ray.mask[k] = 0xFFFFFFFFu;
      rh.ray.id[k] = static_cast<unsigned>(k);
      rh.ray.flags[k] = 0;
      rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect16(valid, impl_->scene, &ctx, &rh);
    for (std::size_t k = 0; k < n; ++k) {
      RayHit& out = hits[base + k];
      out = RayHit{};
      if (rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID) {
        const Ray& r = rays[base + k];
        impl_->FillHit(rh.hit.primID[k], rh.ray.tfar[k], r.origin_W, r.direction_W, &out);
      }
    }
  }
}

bool RayCaster::Occluded(const Ray& ray) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay r;
  r.org_x = ray.origin_W.x();
  r.org_y = ray.origin_W.y();
  r.org_z = ray.origin_W.z();
  r.dir_x = ray.direction_W.x();
  r.dir_y = ray.direction_W.y();
  r.dir_z = ray.direction_W.z();
  r.tnear = ray.t_min_m;
  r.tfar = ray.t_max_m;
  r.time = 0.0f;
  r.mask = 0xFFFFFFFFu;
  r.id = 0;
  r.flags = 0;
  rtcOccluded1(impl_->scene, &ctx, &r);
  return r.tfar < 0.0f;  // Embree sets tfar = -inf when occluded
}

void RayCaster::OccludedMany(std::span<const Ray> rays, std::span<std::uint8_t> occluded, bool coherent) const {
  if (rays.size() != occluded.size()) {
    throw std::invalid_argument(fmt::format("OccludedMany: {} rays but {} result slots", rays.size(), occluded.size()));
  }
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  alignas(64) RTCRay16 r16;
  alignas(64) int valid[16];
  for (std::size_t base = 0; base < rays.size(); base += 16) {
    const std::size_t n = std::min<std::size_t>(16, rays.size() - base);
    for (std::size_t k = 0; k < 16; ++k) {
      valid[k] = k < n ? -1 : 0;  // masked lanes hold a copy of a real ray (see CastMany)
      const Ray& r = rays[base + (k < n ? k : 0)];
      r16.org_x[k] = r.origin_W.x();
      r16.org_y[k] = r.origin_W.y();
      r16.org_z[k] = r.origin_W.z();
      r16.dir_x[k] = r.direction_W.x();
      r16.dir_y[k] = r.direction_W.y();
      r16.dir_z[k] = r.direction_W.z();
      r16.tnear[k] = r.t_min_m;
      r16.tfar[k] = r.t_max_m;
      r16.time[k] = 0.0f;
      r16.mask[k] = 0xFFFFFFFFu;
      r16.id[k] = static_cast<unsigned>(k);
      r16.flags[k] = 0;
    }
    rtcOccluded16(valid, impl_->scene, &ctx, &r16);
    for (std::size_t k = 0; k < n; ++k) occluded[base + k] = r16.tfar[k] < 0.0f ? 1 : 0;
  }
}

std::optional<ClosestPoint> RayCaster::Closest(const Vec3f& p_W, float radius_m) const {
  if (impl_->triangles.empty() || !(radius_m > 0.0f)) return std::nullopt;
  alignas(16) RTCPointQuery q;
  q.x = p_W.x();
  q.y = p_W.y();
  q.z = p_W.z();
  q.time = 0.0f;
  q.radius = radius_m;
  RTCPointQueryContext ctx;
  rtcInitPointQueryContext(&ctx);
  PointQueryState state{impl_.get(), {}};
  rtcPointQuery(impl_->scene, &q, &ctx, PointQueryCallback, &state);
  if (state.best.triangle == kNoTriangle) return std::nullopt;
  return state.best;
}

std::size_t RayCaster::TriangleCount() const { return impl_->triangles.size(); }
const Rgb& RayCaster::ColourOf(std::uint32_t triangle) const { return impl_->colours.at(triangle); }
Label RayCaster::LabelOfTriangle(std::uint32_t triangle) const { return impl_->labels.at(triangle); }
double RayCaster::BuildSeconds() const { return impl_->build_s; }

}  // namespace airhunt::world
