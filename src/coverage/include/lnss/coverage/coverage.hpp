// lnss/coverage/coverage.hpp — what a user on the Moon gets from an LNSS constellation: the
// satellites above its mask, their geometry (DOP) and its position and time error.
//
// Concept: a Site is a point above the lunar sphere (latitude, longitude in the Moon's
// mean-Earth frame, height) with its local east-north-up axes and an elevation mask. At each
// epoch the kernel takes the site and the LNSS positions in one frame (the caller rotates the
// site into it), keeps the satellites at or above the mask (on a sphere, a line from a point on
// or above the surface at a non-negative elevation does not meet the sphere again), and forms the
// weighted least-squares geometry of a pseudorange fix with a receiver clock:
//   H row i = [-e_i^T, 1] (e_i the unit line of sight in ENU), W = diag(1/sigma_i^2),
//   G = (H^T H)^-1 (DOP, unweighted), C = (H^T W H)^-1 (the error covariance with each
//   satellite's own UERE sigma_i, in m^2):
//   GDOP = sqrt(tr G), PDOP = sqrt(G_EE + G_NN + G_UU), HDOP = sqrt(G_EE + G_NN), VDOP = sqrt(G_UU),
//   TDOP = sqrt(G_tt) (Misra & Enge 2011, sec. 6.1; Kaplan & Hegarty 2017, sec. 11.2).
//
//   std::vector<Site> sites = gridSites(grid);
//   EpochGeometry g = siteGeometry(site_in_frame, enu_axes_in_frame, mask, lnss_positions, sigmas);
#pragma once

#include <Eigen/Core>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace lnss::coverage {

inline constexpr double kMoonRadius_m = 1737.4e3;  //!< IAU mean radius (the shapes' sphere)

//! Azimuths of a site's terrain horizon (every 5 deg from north toward east).
inline constexpr int kHorizonAzimuths = 72;

struct Site {
  std::string name;          //!< "" for a grid point
  double lat_rad = 0.0, lon_rad = 0.0, height_m = 0.0;
  double mask_rad = 0.0;     //!< elevation mask
  Eigen::Vector3d position_me_m = Eigen::Vector3d::Zero();  //!< MoonME, on the sphere + height
  Eigen::Matrix3d enu_me = Eigen::Matrix3d::Identity();     //!< columns: east, north, up in MoonME
  bool named = false;
  double surface_radius_m = kMoonRadius_m;  //!< the surface under the site (terrain: the mesh's)
  //! The terrain horizon's elevation [rad] at kHorizonAzimuths azimuths (empty: the sphere).
  std::vector<double> horizon_rad;
  //! The horizon at azimuth az (from north toward east) [rad], linear between the tabulated ones.
  double horizonAt(double az_rad) const;
  //! Puts the site height_m above a surface of radius r [m] (keeps its direction).
  void standOn(double surface_radius_m);
};
//! A site at (lat, lon) [rad] on the lunar sphere plus height_m; InputError (naming `where`) for
//! a latitude outside [-90, 90] deg, a mask outside [0, 90) deg or a height below -10 km.
Site makeSite(std::string name, double lat_deg, double lon_deg, double height_m, double mask_deg, const std::string& where);

//! Rings of latitude every spacing_km along the meridian from lat_min to lat_max [deg] (the
//! poles as single points), each ring holding round(2 pi R cos(lat) / spacing) equally spaced
//! longitudes inside [lon_min, lon_max): sites about spacing_km apart over the region.
std::vector<Site> gridSites(double lat_min_deg, double lat_max_deg, double lon_min_deg, double lon_max_deg,
                            double spacing_km, double height_m, double mask_deg, const std::string& where);

//! One site at one epoch.
struct EpochGeometry {
  int visible = 0;               //!< satellites at or above the mask
  bool fix = false;              //!< >= 4 visible and a well-conditioned geometry
  double gdop = 0, pdop = 0, hdop = 0, vdop = 0, tdop = 0;
  double position_sigma_m = 0;   //!< sqrt(C_EE + C_NN + C_UU), with each satellite's UERE
  double time_sigma_m = 0;       //!< sqrt(C_tt) [m of c dt]
};
/*! Given:  site [m] and its ENU axes (columns) in the frame of `sats` [m]; the elevation mask
 *          [rad]; each satellite's UERE sigma [m] (> 0); optionally the Site whose terrain
 *          horizon also masks (a satellite is visible above max(mask, horizon(azimuth))).
 *  Returned: the count above the mask and, with >= 4 of them, the DOPs and error sigmas. */
EpochGeometry siteGeometry(const Eigen::Vector3d& site, const Eigen::Matrix3d& enu, double mask_rad,
                           std::span<const Eigen::Vector3d> sats, std::span<const double> uere_m,
                           const Site* horizon = nullptr);

//! A site's figures over a run of epochs.
struct SiteMetrics {
  double availability_ge1_percent = 0, availability_ge4_percent = 0;
  double gdop_mean = 0, pdop_mean = 0, pdop_median = 0, pdop_p95 = 0, hdop_mean = 0, vdop_mean = 0, tdop_mean = 0;
  double max_outage_s = 0;  //!< the longest run of epochs without a 4-satellite fix, x step
  //! The 95th percentile over the fix epochs of position_sigma_m (PDOP x UERE with equal UEREs).
  double position_error_p95_m = 0;
};
//! From one site's per-epoch geometries on a grid of step_s.
SiteMetrics siteMetrics(std::span<const EpochGeometry> series, double step_s);

//! The names of the SiteMetrics fields (the metric columns of sites.csv), in that order.
inline constexpr const char* kSiteMetricNames[] = {
    "availability_ge1_percent", "availability_ge4_percent", "gdop_mean", "pdop_mean", "pdop_median", "pdop_p95",
    "hdop_mean", "vdop_mean", "tdop_mean", "max_outage_s", "position_error_p95_m"};
//! The metric of that name; nullptr-like false if there is none.
bool siteMetric(const SiteMetrics& m, std::string_view name, double& value);

}  // namespace lnss::coverage
