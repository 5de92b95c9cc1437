// lnss/shapes/segment_clip.hpp — the piece of a segment inside a ball, in double precision.
//
// Concept: only the chord of a GPS -> LNSS segment inside a body's bounding ball can meet the
// body's mesh, so the mesh engines (Embree, CGAL) are asked about that chord (tens of km for a
// grazing line) instead of the whole ~400 000 km segment: STYLE.md's "clip the segment to the
// body's bounding sphere in double and cast only the short piece".
//
// Conventions: the segment is p(t) = o + t d in the body-centred frame (the ball's centre is the
// origin), metres; t in [t_lo, t_hi] is the part to consider (the caller's endpoint margins, e.g.
// [m / |d|, 1 - m / |d|]). The ball is open: a line that only touches the sphere has no chord.
//
//   if (const auto c = clipSegmentToBall(o, d, r_out_m, t_lo, t_hi))
//     castRay(o + c->t0 * d, (c->t1 - c->t0) * d);   // else: the segment misses the ball
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>

namespace lnss::shapes {

//! Parameters t0 < t1 of the chord o + t d, t in [t0, t1].
struct Chord {
  double t0, t1;
};

/*! Given:    o, d      segment start and direction (end - start) [m], ball-centred frame
 *            radius_m  ball radius [m]
 *            t_lo, t_hi  the parameter range to keep
 *  Returned: the chord's parameters clipped to [t_lo, t_hi]: with t_c = -o.d / |d|^2 (closest
 *            approach of the line) and h = sqrt((R^2 - |o + t_c d|^2) / |d|^2) (half chord),
 *            [max(t_c - h, t_lo), min(t_c + h, t_hi)]; nullopt if the line misses the ball
 *            (h^2 <= 0), d = 0, or that interval is empty.
 *  Notes:    |o + t d| = R at t_c -+ h (closed form of |o + t d|^2 = R^2). */
inline std::optional<Chord> clipSegmentToBall(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double radius_m,
                                              double t_lo, double t_hi) {
  const double dd = d.squaredNorm();
  if (!(dd > 0.0)) return std::nullopt;
  const double tc = -o.dot(d) / dd;
  const double h2 = (radius_m * radius_m - (o + tc * d).squaredNorm()) / dd;
  if (!(h2 > 0.0)) return std::nullopt;
  const double h = std::sqrt(h2);
  const double t0 = std::max(tc - h, t_lo), t1 = std::min(tc + h, t_hi);
  if (!(t1 > t0)) return std::nullopt;
  return Chord{t0, t1};
}

//! The part t in [t_lo, t_hi] of a segment of length `len_m` that an engine considers: the
//! first and last `margin_m` are left out (an endpoint on a body's surface does not block it).
struct InnerSpan {
  double t_lo, t_hi;
};
inline InnerSpan innerSpan(double len_m, double margin_m) {
  if (len_m > 2.0 * margin_m) return {margin_m / len_m, 1.0 - margin_m / len_m};
  return {0.5, 0.5};
}

//! What a body's bounding shells say of a segment: every point of the body lies within r_out of
//! its centre and the ball of radius r_in lies inside it, so the closest approach of the span
//! decides the segment unless it falls in between.
enum class ShellVerdict : std::uint8_t { Clear = 0, Blocked = 1, Straddles = 2 };

/*! Given:    o, d   segment start and direction (end - start) [m], body-centred, any axes
 *            span   innerSpan of the segment; r_in_m <= r_out_m the shells [m]
 *  Returned: Clear when the span's closest approach to the centre is >= r_out, Blocked when it
 *            is < r_in, else Straddles (the mesh decides).
 *  By components and without a branch on the data, so that the visibility kernel's lanes
 *  (src/visibility/line_lanes.cpp) vectorise it; shellVerdict below is the same function. */
inline std::uint8_t shellVerdictComponents(double ox, double oy, double oz, double dx, double dy, double dz, double t_lo,
                                           double t_hi, double r_in_m, double r_out_m) {
  const double dd = dx * dx + dy * dy + dz * dz;
  // The division by a safe denominator and then the choice: no branch (and no trap) per lane.
  const double tc = dd > 0.0 ? -(ox * dx + oy * dy + oz * dz) / (dd > 0.0 ? dd : 1.0) : t_lo;  // unclamped closest approach
  const double tm = std::min(std::max(tc, t_lo), t_hi);  // std::clamp's value
  const double qx = ox + tm * dx, qy = oy + tm * dy, qz = oz + tm * dz;
  const double rho2 = qx * qx + qy * qy + qz * qz;
  const auto clear = static_cast<std::uint8_t>(ShellVerdict::Clear), blocked = static_cast<std::uint8_t>(ShellVerdict::Blocked),
             straddles = static_cast<std::uint8_t>(ShellVerdict::Straddles);
  return rho2 >= r_out_m * r_out_m ? clear : (rho2 < r_in_m * r_in_m ? blocked : straddles);
}

inline ShellVerdict shellVerdict(const Eigen::Vector3d& o, const Eigen::Vector3d& d, InnerSpan span, double r_in_m,
                                 double r_out_m) {
  return static_cast<ShellVerdict>(
      shellVerdictComponents(o.x(), o.y(), o.z(), d.x(), d.y(), d.z(), span.t_lo, span.t_hi, r_in_m, r_out_m));
}

}  // namespace lnss::shapes
