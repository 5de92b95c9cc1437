#include "lnss/shapes/embree_occluder.hpp"

#include "lnss/shapes/cgal_occluder.hpp"

#include <Eigen/Geometry>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cassert>
#include <cmath>
#include <limits>
#include <vector>

#include "embree_handles.hpp"
#include "lnss/core/error.hpp"
#include "lnss/shapes/segment_clip.hpp"

namespace lnss::shapes {

using namespace detail;

void EmbreeOccluderSettings::validate() const {
  std::vector<InputError> errs;
  auto need = [&](bool ok, const char* field, const char* expected) {
    if (!ok) errs.emplace_back("EmbreeOccluderSettings", 0, field, expected);
  };
  need(shell_margin_m >= 0.0 && std::isfinite(shell_margin_m), "shell_margin_m", ">= 0 [m]");
  need(endpoint_margin_m >= 0.0 && std::isfinite(endpoint_margin_m), "endpoint_margin_m",
       ">= 0 [m]");
  need(threads >= 0, "threads", ">= 0 (0 = all cores)");
  need(exact_band_m >= 0.0 && exact_band_m < 1e4 && std::isfinite(exact_band_m), "exact_band_m", "in [0, 1e4) [m]");
  need(moon_exact_band_m > 0.0 && moon_exact_band_m < 1e4 && std::isfinite(moon_exact_band_m), "moon_exact_band_m",
       "in (0, 1e4) [m]");
  if (!errs.empty()) throw InputError::combine(errs);
}

namespace {

constexpr std::size_t kChunk = 256;  // segments per ray stream

struct Body {
  SceneHandle scene;  //!< the mesh, or its outer offset (+band) in the exact mode
  SceneHandle inner;  //!< exact mode: the inner offset (-band)
  bool committed = false;
  double r_in_m = 0.0;   //!< [m]
  double r_out_m = 0.0;  //!< [m]
  // Exact mode: the CGAL tester on the double mesh, built with the scenes (an acceleration
  // structure of the occluder like the BVHs; queries then need no lock).
  std::unique_ptr<const CgalSegmentTester> exact;
  const CgalSegmentTester& tester() const { return *exact; }
};

// Vertex normals (sum of the incident faces' area-weighted normals), for the offset meshes.
std::vector<Eigen::Vector3d> vertexNormals(const TriangleMesh& m) {
  std::vector<Eigen::Vector3d> n(m.vertices_m.size(), Eigen::Vector3d::Zero());
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d f = (m.vertices_m[t[1]] - m.vertices_m[t[0]]).cross(m.vertices_m[t[2]] - m.vertices_m[t[0]]);
    for (int k = 0; k < 3; ++k) n[t[k]] += f;
  }
  for (auto& v : n) {
    const double l = v.norm();
    v = l > 0 ? Eigen::Vector3d(v / l) : Eigen::Vector3d::Zero();
  }
  return n;
}

enum : std::uint8_t { kClear = 0, kBlocked = 1, kPending = 2 };

}  // namespace

struct EmbreeOccluder::Impl {
  EmbreeOccluderSettings settings;
  std::unique_ptr<DeviceErrors> errors = std::make_unique<DeviceErrors>();
  DeviceHandle device;
  Body earth, moon;
  mutable tbb::task_arena arena;
  mutable std::atomic<std::uint64_t> segments{0}, rays{0}, exact_tests{0};

  explicit Impl(const EmbreeOccluderSettings& s)
      : settings(s), arena(s.threads > 0 ? s.threads : tbb::task_arena::automatic) {}

  SceneHandle scene(const TriangleMesh& mesh, const std::vector<Eigen::Vector3d>& normals, double offset_m) {
    SceneHandle sc(rtcNewScene(device.get()));
    errors->throwIfError("rtcNewScene");
    rtcSetSceneFlags(sc.get(), settings.robust ? RTC_SCENE_FLAG_ROBUST : RTC_SCENE_FLAG_NONE);
    rtcSetSceneBuildQuality(sc.get(), RTC_BUILD_QUALITY_HIGH);
    GeometryHandle geom(rtcNewGeometry(device.get(), RTC_GEOMETRY_TYPE_TRIANGLE));
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom.get(), RTC_BUFFER_TYPE_VERTEX, 0,
                                                          RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                          mesh.vertices_m.size()));
    auto* ix = static_cast<std::uint32_t*>(rtcSetNewGeometryBuffer(
        geom.get(), RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(std::uint32_t),
        mesh.triangles.size()));
    errors->throwIfError("rtcSetNewGeometryBuffer");
    for (std::size_t i = 0; i < mesh.vertices_m.size(); ++i) {
      const Eigen::Vector3d p = offset_m == 0.0 ? mesh.vertices_m[i] : Eigen::Vector3d(mesh.vertices_m[i] + offset_m * normals[i]);
      for (int k = 0; k < 3; ++k) v[3 * i + k] = static_cast<float>(p[k]);
    }
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
      for (int k = 0; k < 3; ++k) ix[3 * i + k] = mesh.triangles[i][k];
    rtcCommitGeometry(geom.get());
    rtcAttachGeometry(sc.get(), geom.get());
    geom.reset();  // the scene holds its own reference
    rtcCommitScene(sc.get());
    errors->throwIfError("rtcCommitScene");
    return sc;
  }

  Body build(const TriangleMesh& mesh, double band_m) {
    if (mesh.vertices_m.empty() || mesh.triangles.empty())
      throw InputError(mesh.name, 0, "triangles", "a non-empty closed mesh");
    double r_in = std::numeric_limits<double>::infinity();
    for (const auto& t : mesh.triangles) {
      for (int k = 0; k < 3; ++k)
        if (t[k] >= mesh.vertices_m.size()) throw InputError(mesh.name, 0, "triangles", "indices < vertex count");
      const Eigen::Vector3d& a = mesh.vertices_m[t[0]];
      const Eigen::Vector3d n = (mesh.vertices_m[t[1]] - a).cross(mesh.vertices_m[t[2]] - a);
      const double nn = n.norm();
      if (nn > 0.0) r_in = std::min(r_in, std::abs(n.dot(a)) / nn);
    }
    Body body;
    const bool exact = settings.mode == EmbreeMode::Hybrid && settings.exact_band_m > 0.0;
    const double band = exact ? band_m : 0.0;
    const std::vector<Eigen::Vector3d> normals = exact ? vertexNormals(mesh) : std::vector<Eigen::Vector3d>{};
    body.scene = scene(mesh, normals, band);
    if (exact) {
      body.inner = scene(mesh, normals, -band);
      body.exact = std::make_unique<const CgalSegmentTester>(mesh, /*check=*/false);  // checked before
    }
    body.committed = true;
    body.r_in_m = std::max(0.0, r_in - settings.shell_margin_m);
    body.r_out_m = mesh.maxRadius_m() + band + settings.shell_margin_m;
    return body;
  }

  // Decides one body for one segment (o, d in the body frame, double). Fills `ray` if pending.
  std::uint8_t prepare(const Body& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                       RTCRay& ray) const {
    const InnerSpan span = innerSpan(d.norm(), settings.endpoint_margin_m);
    if (settings.mode == EmbreeMode::EmbreeOnly) {
      fill(ray, o, d, static_cast<float>(span.t_lo), static_cast<float>(span.t_hi));
      return kPending;
    }
    switch (shellVerdict(o, d, span, b.r_in_m, b.r_out_m)) {
      case ShellVerdict::Clear: return kClear;
      case ShellVerdict::Blocked: return kBlocked;
      case ShellVerdict::Straddles: break;
    }
    const std::optional<Chord> c = clipSegmentToBall(o, d, b.r_out_m, span.t_lo, span.t_hi);
    if (!c) return kClear;
    fill(ray, o + c->t0 * d, (c->t1 - c->t0) * d, 0.0f, 1.0f);
    return kPending;
  }

  static void fill(RTCRay& ray, const Eigen::Vector3d& o, const Eigen::Vector3d& d, float tnear,
                   float tfar) {
    ray.org_x = static_cast<float>(o.x());
    ray.org_y = static_cast<float>(o.y());
    ray.org_z = static_cast<float>(o.z());
    ray.tnear = tnear;
    ray.dir_x = static_cast<float>(d.x());
    ray.dir_y = static_cast<float>(d.y());
    ray.dir_z = static_cast<float>(d.z());
    ray.time = 0.0f;
    ray.tfar = tfar;
    ray.mask = 0xFFFFFFFFu;
    ray.id = 0;
    ray.flags = 0;
  }

  template <class PoseOf>
  void run(std::span<const Segment> segs, PoseOf pose_of, std::span<Blocker> out) const {
    assert(earth.committed && moon.committed);
    if (!earth.committed || !moon.committed)
      throw Error("EmbreeOccluder: query before the scenes were committed");
    std::atomic<std::uint64_t> cast{0};
    arena.execute([&] {
      tbb::parallel_for(
          tbb::blocked_range<std::size_t>(0, segs.size(), kChunk),
          [&](const tbb::blocked_range<std::size_t>& r) {
            alignas(16) RTCRay er[kChunk];
            alignas(16) RTCRay mr[kChunk];
            std::uint32_t ei[kChunk], mi[kChunk];
            std::uint8_t es[kChunk], ms[kChunk];
            std::size_t ne = 0, nm = 0;
            const std::size_t n = r.size();
            for (std::size_t k = 0; k < n; ++k) {
              const Segment& s = segs[r.begin() + k];
              const EpochPoses& p = pose_of(r.begin() + k);
              const Eigen::Matrix3d& Re = p.earth.rotation;
              const Eigen::Vector3d oe = Re.transpose() * (s.from_m - p.earth.translation_m);
              const Eigen::Vector3d de = Re.transpose() * (s.to_m - s.from_m);
              es[k] = prepare(earth, oe, de, er[ne]);
              if (es[k] == kPending) ei[ne++] = static_cast<std::uint32_t>(k);
              if (es[k] == kBlocked) {
                ms[k] = kClear;
                continue;
              }
              const Eigen::Matrix3d& Rm = p.moon.rotation;
              const Eigen::Vector3d om = Rm.transpose() * (s.from_m - p.moon.translation_m);
              const Eigen::Vector3d dm = Rm.transpose() * (s.to_m - s.from_m);
              ms[k] = prepare(moon, om, dm, mr[nm]);
              if (ms[k] == kPending) mi[nm++] = static_cast<std::uint32_t>(k);
            }
            RTCIntersectContext ctx;
            rtcInitIntersectContext(&ctx);
            ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
            const bool exact = earth.inner.get() != nullptr;
            alignas(16) RTCRay er2[kChunk];
            alignas(16) RTCRay mr2[kChunk];
            if (exact) {
              std::copy(er, er + ne, er2);
              std::copy(mr, mr + nm, mr2);
            }
            if (ne) rtcOccluded1M(earth.scene.get(), &ctx, er, static_cast<unsigned>(ne), sizeof(RTCRay));
            if (nm) rtcOccluded1M(moon.scene.get(), &ctx, mr, static_cast<unsigned>(nm), sizeof(RTCRay));
            for (std::size_t j = 0; j < ne; ++j) es[ei[j]] = er[j].tfar < 0.0f ? kBlocked : kClear;
            for (std::size_t j = 0; j < nm; ++j) ms[mi[j]] = mr[j].tfar < 0.0f ? kBlocked : kClear;
            if (exact) {
              // Lines that hit the outer offset (+band) but not the inner one (-band) pass within
              // the band of the true surface, where float rounding (<= 1.5 m) could decide them
              // wrongly: the CGAL tester decides them exactly on the double mesh and segment.
              auto refine = [&](const Body& b, RTCRay* first, RTCRay* second, std::size_t cnt, const std::uint32_t* idx,
                                std::uint8_t* state, bool is_earth) {
                std::size_t nh = 0;
                std::uint32_t hit[kChunk];
                for (std::size_t j = 0; j < cnt; ++j)
                  if (first[j].tfar < 0.0f) {
                    second[nh] = second[j];
                    hit[nh++] = static_cast<std::uint32_t>(j);
                  }
                if (!nh) return;
                rtcOccluded1M(b.inner.get(), &ctx, second, static_cast<unsigned>(nh), sizeof(RTCRay));
                for (std::size_t q = 0; q < nh; ++q) {
                  if (second[q].tfar < 0.0f) continue;  // deep: blocked
                  const std::size_t k = idx[hit[q]];
                  const Segment& s = segs[r.begin() + k];
                  const BodyPose& bp = is_earth ? pose_of(r.begin() + k).earth : pose_of(r.begin() + k).moon;
                  const Eigen::Vector3d a = bp.rotation.transpose() * (s.from_m - bp.translation_m);
                  const Eigen::Vector3d c = bp.rotation.transpose() * (s.to_m - bp.translation_m);
                  state[k] = b.tester().blocks(a, c, settings.endpoint_margin_m) ? kBlocked : kClear;
                  exact_tests.fetch_add(1, std::memory_order_relaxed);
                }
              };
              refine(earth, er, er2, ne, ei, es, true);
              refine(moon, mr, mr2, nm, mi, ms, false);
            }
            for (std::size_t k = 0; k < n; ++k)
              out[r.begin() + k] = es[k] == kBlocked   ? Blocker::Earth
                                   : ms[k] == kBlocked ? Blocker::Moon
                                                       : Blocker::None;
            cast.fetch_add(ne + nm, std::memory_order_relaxed);
          },
          tbb::simple_partitioner());
    });
    segments.store(segs.size());
    rays.store(cast.load());
    errors->throwIfError("rtcOccluded1M");
  }
};

EmbreeOccluder::EmbreeOccluder(const TriangleMesh& earth, const TriangleMesh& moon,
                               EmbreeOccluderSettings settings) {
  settings.validate();
  impl_ = std::make_unique<Impl>(settings);
  impl_->device = DeviceHandle(rtcNewDevice(nullptr));
  if (!impl_->device) throw Error("EmbreeOccluder: rtcNewDevice failed (error " +
                                  std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))) + ")");
  rtcSetDeviceErrorFunction(impl_->device.get(), &DeviceErrors::callback, impl_->errors.get());
  impl_->earth = impl_->build(earth, impl_->settings.exact_band_m);
  impl_->moon = impl_->build(moon, impl_->settings.moon_exact_band_m);
}

EmbreeOccluder::~EmbreeOccluder() {
  if (impl_) {  // scenes before the device
    impl_->earth.scene.reset();
    impl_->moon.scene.reset();
    impl_->earth.inner.reset();
    impl_->moon.inner.reset();
  }
}
EmbreeOccluder::EmbreeOccluder(EmbreeOccluder&&) noexcept = default;
EmbreeOccluder& EmbreeOccluder::operator=(EmbreeOccluder&&) noexcept = default;

void EmbreeOccluder::setPoses(const BodyPose& earth, const BodyPose& moon) { poses_ = {earth, moon}; }

std::optional<BoundingShells> EmbreeOccluder::shells() const {
  if (impl_->settings.mode != EmbreeMode::Hybrid) return std::nullopt;
  return BoundingShells{impl_->earth.r_in_m, impl_->earth.r_out_m, impl_->moon.r_in_m, impl_->moon.r_out_m,
                        impl_->settings.endpoint_margin_m};
}

std::string_view EmbreeOccluder::name() const {
  return impl_->settings.mode == EmbreeMode::Hybrid ? "embree-hybrid" : "embree-only";
}

void EmbreeOccluder::occluded(std::span<const Segment> segs, std::span<Blocker> out) const {
  if (out.size() != segs.size())
    throw InputError("EmbreeOccluder::occluded", 0, "out", "out.size() == segs.size()");
  const EpochPoses& p = poses_;
  impl_->run(segs, [&p](std::size_t) -> const EpochPoses& { return p; }, out);
}

void EmbreeOccluder::occludedPosed(std::span<const Segment> segs,
                                   std::span<const std::uint32_t> pose_index,
                                   std::span<const EpochPoses> poses, std::span<Blocker> out) const {
  if (out.size() != segs.size() || pose_index.size() != segs.size())
    throw InputError("EmbreeOccluder::occludedPosed", 0, "out, pose_index", "the same size as segs");
  for (std::uint32_t k : pose_index)
    if (k >= poses.size())
      throw InputError("EmbreeOccluder::occludedPosed", 0, "pose_index", "< poses.size()");
  impl_->run(segs, [&](std::size_t i) -> const EpochPoses& { return poses[pose_index[i]]; }, out);
}

EmbreeBatchStats EmbreeOccluder::lastStats() const {
  return {impl_->segments.load(), impl_->rays.load(), impl_->exact_tests.load()};
}
double EmbreeOccluder::earthInnerRadius_m() const { return impl_->earth.r_in_m; }
double EmbreeOccluder::earthOuterRadius_m() const { return impl_->earth.r_out_m; }
double EmbreeOccluder::moonInnerRadius_m() const { return impl_->moon.r_in_m; }
double EmbreeOccluder::moonOuterRadius_m() const { return impl_->moon.r_out_m; }

}  // namespace lnss::shapes
