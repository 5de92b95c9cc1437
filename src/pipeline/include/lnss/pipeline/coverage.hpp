// lnss/pipeline/coverage.hpp — the "coverage" stage: what users on the Moon get from the scene's
// LNSS satellites ([[users]] sites and the [user_grid]), on the lunar sphere.
//
// Each LNSS satellite's UERE comes from its own timing run (its visibility timeline, the scene's
// error model, the [coverage] clock and m: pipeline::estimate's lunar_uere_m), not a constant,
// unless [coverage] uere_m sets one for all. The sites are rotated from the Moon's mean-Earth
// frame into the LNSS satellites' Moon-centred inertial frame with the shared attitude tables.
//
//   const CoverageResult c = computeCoverage(env, geo, span, trajectories, lnssUere(env, geo, span, trajectories));
//   writeCoverage(c, "out/cov", {{"provenance", env.provenance()}});
#pragma once

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "lnss/coverage/coverage.hpp"
#include "lnss/pipeline/observe.hpp"

namespace lnss::pipeline {

//! The scene's users: its [[users]] sites (named) and its [user_grid]; InputError (naming the
//! scene and field) when there are none.
std::vector<coverage::Site> sceneSites(const scene::SceneSettings& scene);

/*! Stands each site on the terrain of `occluder`'s Moon (its mesh in the MoonME frame) and
 *  computes its horizon, both by ray casting through the one Occluder interface:
 *   - the surface radius under the site by bisection on the radial line (a point inside the
 *     terrain blocks the segment from it straight up; a DEM is a height field, so a point above
 *     it does not), 20 steps over [R - 12 km, R + 12 km]: 2.3 cm;
 *   - the horizon at kHorizonAzimuths azimuths by bisection on the elevation of a segment from
 *     the site (height_m above the surface) out to `range_m`, 14 steps over [-30, 60] deg:
 *     0.006 deg. Terrain beyond range_m is left out (at 300 km the lunar curvature alone drops
 *     it 2.6 deg below the horizontal).
 *  InputError naming `where` when the occluder's Moon is not in MoonME (site latitudes and
 *  longitudes are mean-Earth ones). */
void applyTerrain(std::vector<coverage::Site>& sites, const shapes::Occluder& occluder, FrameId moon_frame,
                  const std::string& where, double range_m = 300e3);

//! Each LNSS satellite's lunar UERE [m] (in `trajectories`' order): [coverage] uere_m, or a
//! timing run on its own timeline. `runs_s` receives the time of those runs.
std::vector<double> lnssUere(const Environment& env, const SharedGeometry& geometry, const RunSpan& span,
                             const std::vector<std::pair<std::string, orbit::Trajectory>>& trajectories, double* runs_s = nullptr);

struct CoverageResult {
  std::vector<coverage::Site> sites;
  std::vector<coverage::SiteMetrics> metrics;                      //!< per site
  std::vector<std::uint8_t> computed;                              //!< per site: this part computed it
  std::vector<std::vector<coverage::EpochGeometry>> named_series;  //!< per named site, every epoch
  std::vector<std::string> lnss;                                   //!< the constellation
  std::vector<double> uere_m;                                      //!< per LNSS satellite
  Epoch start;
  double step_s = 60.0;
  std::size_t epochs = 0;
  double coverage_s = 0.0;  //!< [s] wall time of the geometry over every site and epoch
  double terrain_s = 0.0;   //!< [s] wall time of the surfaces and horizons (terrain runs)
  bool terrain = false;
  /*! summary.json: the constellation and its UEREs, the grid, the statistics over sites of every
   *  metric (mean, min, max), the named sites' metrics. */
  nlohmann::json toJson() const;
};

//! InputError (naming `where` and the site's field) for a site outside the DEM terrain's
//! coverage (bodies.moon_dem_coverage: polar caps without a global grid); nothing otherwise.
void requireSitesOnTerrain(const std::vector<coverage::Site>& sites, const BodyShapes& bodies, const std::string& where);

/*! `terrain` (the scene's bodies, moon = "dem"): stand the sites on the Moon mesh and mask by
 *  their horizons (applyTerrain on geometry.occluder), refusing (InputError naming the site's
 *  field) a site outside the DEMs' coverage; nullptr: the sphere. `part` of `parts` (MPI ranks): the grid
 *  sites i with i % parts == part, and every named site; the others' metrics are left empty
 *  (computed[i] == 0) for the caller to gather (mergeCoverageParts). */
CoverageResult computeCoverage(const Environment& env, const SharedGeometry& geometry, const RunSpan& span,
                               const std::vector<std::pair<std::string, orbit::Trajectory>>& trajectories,
                               const std::vector<double>& uere_m, const BodyShapes* terrain = nullptr, int part = 0,
                               int parts = 1);

/*! The checks `lnss coverage` makes before any work (cheap, naming the field, exit 2): users in
 *  the scene, at least one LNSS satellite, a known [coverage] clock and, for `terrain`, a DEM Moon. */
void checkCoverageScene(const scene::SceneSettings& scene, bool terrain);

//! A whole coverage run and the time its UERE timing runs took.
struct CoverageRun {
  CoverageResult result;
  double uere_runs_s = 0.0;
};
/*! The steps of `lnss coverage` after the scene checks: the shared geometry, each LNSS
 *  trajectory, each satellite's UERE (lnssUere) and computeCoverage of part `part` of `parts`
 *  (which refuses sites outside the terrain's coverage). */
CoverageRun runCoverage(const Environment& env, const BodyShapes& bodies, bool terrain, int part = 0, int parts = 1);

//! The metrics this part computed (grid sites), as text for an MPI gather.
std::string coveragePartText(const CoverageResult& c);
//! Fills `c`'s metrics from other parts' texts (their computed sites); exact (doubles round-trip).
void mergeCoverageParts(CoverageResult& c, const std::vector<std::string>& parts);

//! The `site` column of sites.csv for site i: its name, or "grid<i>" for a grid point.
std::string siteLabel(const CoverageResult& c, std::size_t i);

/*! DIR/summary.json, DIR/sites.csv (site, lat_deg, lon_deg, availability_ge1_percent,
 *  availability_ge4_percent, gdop_mean, pdop_mean, pdop_median, pdop_p95, hdop_mean, vdop_mean,
 *  tdop_mean, max_outage_s, position_error_p95_m) and DIR/series_<site>.csv per named site
 *  (utc, t_s, visible, gdop, pdop, hdop, vdop, tdop, position_sigma_m, time_sigma_m), atomically. */
nlohmann::json writeCoverage(const CoverageResult& c, const std::filesystem::path& dir,
                             const nlohmann::json& extra = nlohmann::json::object());

}  // namespace lnss::pipeline
