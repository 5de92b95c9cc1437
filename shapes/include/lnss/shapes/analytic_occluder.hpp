// lnss/shapes/analytic_occluder.hpp — line-of-sight occlusion by an ellipsoidal Earth and a
// spherical Moon, in double precision: the closed-form engine (and the oracle of the others).
//
// Concept: a segment is blocked by a body if some point of it, away from its endpoints, lies
// strictly inside the body's ellipsoid. Scaling the body frame by diag(1/a, 1/b, 1/c) maps the
// ellipsoid to the unit sphere and the segment to a segment; the squared scaled radius along it
// is a quadratic in the segment parameter t in [0,1], minimised in closed form (no root finding,
// no allocation, no branch on the discriminant).
//
// Conventions:
//   - Body frame: x_body = R^T (x_common - t) for a BodyPose {R, t}; ellipsoid semi-axes along
//     body x, y, z [m]. Earth: WGS84 spheroid (a, a, b) in ITRF; Moon: sphere in MoonME/MoonPA.
//   - Endpoint margin: the first and last `endpoint_margin_m` of a segment (default 1 mm) are not
//     tested, so an antenna sitting exactly on a surface and looking outward is clear; a body
//     that contains an endpoint deeper than that margin still blocks (the inner part of the
//     segment is inside it).
//   - Grazing distance g [m] (sign convention as Orekit's g-functions): g > 0 clear (the segment
//     passes above the surface), g < 0 blocked (it dips below), g = 0 tangent. Defined as
//     g = min(a,b,c) * (rho_min - 1), rho_min the smallest scaled radius on the segment. Exact
//     for a sphere; for an ellipsoid its sign is exact and |g| <= true distance <= (max/min
//     semi-axis) * |g| (0.34 % for WGS84), i.e. |g| is a conservative (never too large) margin.
//   - Light time: none. The segment is geometric at one epoch; the caller poses the bodies (and
//     could pose them at a retarded time; ~1.3 s over the Earth-Moon distance).
//   - Inflation: the Earth ellipsoid can be inflated by a grazing altitude h (a+h, a+h, b+h), the
//     usual "line of sight must clear h of atmosphere" criterion.
//
//   AnalyticOccluder occ(AnalyticOccluderSettings{});        // WGS84 Earth, 1737.4 km Moon
//   occ.setPoses(earth_pose, moon_pose);                      // one epoch
//   occ.occluded(segments, blockers);                         // blockers[i] == Blocker::None: clear
//   double g_m = grazingDistance_m(from_B, to_B, Ellipsoid::sphere(constants::kMoonMeanRadius_m));
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <span>
#include <string_view>

#include "lnss/core/constants.hpp"
#include "lnss/shapes/occluder.hpp"

namespace lnss::shapes {

//! Default endpoint margin of every occluder [m].
inline constexpr double kEndpointMargin_m = 1e-3;

//! A triaxial ellipsoid centred on the body origin, semi-axes along body x, y, z.
struct Ellipsoid {
  double a_m = 1.0;  //!< semi-axis along x [m]
  double b_m = 1.0;  //!< semi-axis along y [m]
  double c_m = 1.0;  //!< semi-axis along z [m]
  static Ellipsoid sphere(double r_m) { return {r_m, r_m, r_m}; }
  static Ellipsoid spheroid(double equatorial_m, double polar_m) {
    return {equatorial_m, equatorial_m, polar_m};
  }
  double minSemiAxis_m() const;
};

//! Given a segment from_B -> to_B in the body frame [m], an ellipsoid and the endpoint margin [m].
//! Returned: the smallest scaled radius |diag(1/a,1/b,1/c) x| over the segment, endpoint
//! margins excluded (dimensionless; < 1 means the segment enters the ellipsoid).
double minScaledRadius(const Eigen::Vector3d& from_B_m, const Eigen::Vector3d& to_B_m,
                       const Ellipsoid& e, double endpoint_margin_m = kEndpointMargin_m);

//! True if the segment (endpoint margins excluded) passes strictly inside the ellipsoid.
bool segmentHitsEllipsoid(const Eigen::Vector3d& from_B_m, const Eigen::Vector3d& to_B_m,
                          const Ellipsoid& e, double endpoint_margin_m = kEndpointMargin_m);

//! Signed grazing distance g [m]: positive = clear, negative = blocked (see header notes).
double grazingDistance_m(const Eigen::Vector3d& from_B_m, const Eigen::Vector3d& to_B_m,
                         const Ellipsoid& e, double endpoint_margin_m = kEndpointMargin_m);

struct AnalyticOccluderSettings {
  double earth_equatorial_m = constants::kWgs84A_m;  //!< WGS84 a [m]
  double earth_polar_m = constants::kWgs84B_m;       //!< WGS84 b [m]
  double earth_inflation_m = 0.0;             //!< grazing altitude added to both axes [m]
  double moon_radius_m = constants::kMoonMeanRadius_m;  //!< IAU mean radius [m]
  double endpoint_margin_m = kEndpointMargin_m;  //!< [m]
  int threads = 0;                            //!< TBB worker limit for batches (0 = all cores)
  void validate() const;                      //!< throws InputError listing every problem
};

class AnalyticOccluder final : public Occluder {
 public:
  explicit AnalyticOccluder(AnalyticOccluderSettings settings);
  ~AnalyticOccluder() override;

  void setPoses(const BodyPose& earth, const BodyPose& moon) override;
  void occluded(std::span<const Segment> segs, std::span<Blocker> out) const override;
  std::string_view name() const override { return "analytic"; }

  //! Many epochs in one batch: segs[i] is posed by poses[pose_index[i]] (time-ordered workloads).
  void occludedPosed(std::span<const Segment> segs, std::span<const std::uint32_t> pose_index,
                     std::span<const EpochPoses> poses, std::span<Blocker> out) const override;

  //! The single-segment kernel (no allocation).
  Blocker classify(const Segment& s, const EpochPoses& poses) const;

  const AnalyticOccluderSettings& settings() const { return settings_; }

 private:
  AnalyticOccluderSettings settings_;
  Ellipsoid earth_;
  Ellipsoid moon_;
  Eigen::Vector3d earth_inv_;  //!< 1 / semi-axes [1/m]
  Eigen::Vector3d moon_inv_;   //!< [1/m]
  EpochPoses poses_;
  struct Arena;
  std::unique_ptr<Arena> arena_;
};

}  // namespace lnss::shapes
