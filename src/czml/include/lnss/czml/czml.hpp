// lnss/czml/czml.hpp — a scene as CZML, the time-dynamic JSON that CesiumJS (and STK, and
// other viewers) load, and the offline 3D viewer page that opens it.
//
// What the document holds (CZML guide: "CZML Structure", "Packet"; the property names and
// types are those of the czml-writer schema, Schema/*.json; scripts/check_czml.py checks them):
//   - "document": version "1.0", the clock (the export span, current time at its start);
//   - "Moon": the centre of the frame, an ellipsoid of the IAU mean radius (hidden: the viewer's
//     globe is the Moon); "Earth": its sampled position, the WGS 84 ellipsoid and its sampled
//     orientation (ITRF axes);
//   - one entity per LNSS satellite (id = the scene's name: sampled position, point, label and
//     a path one orbital period ahead and behind) and per GNSS satellite (id "G01".., "E01"..);
//   - one polyline per GNSS -> LNSS line of sight (id "los-G01-ELFO") whose positions reference
//     the two satellites' positions ("G01#position", "ELFO#position"), shown only while the
//     line is unblocked, coloured by C/N0 bins and drawn wider inside access intervals.
//
// Frame (the one choice a Moon-centred viewer forces): every position is Moon-centred in the
// Moon's mean-Earth/polar-axis frame (FrameId::MoonME, IAU WGCCRE 2009), written with
// referenceFrame "FIXED". In Cesium, FIXED is the body-fixed frame of the globe, so with a
// Moon-ellipsoid globe these coordinates land on the lunar map (which is in MoonME, as LOLA's).
// "INERTIAL" would mean Earth-centred ICRF to Cesium and cannot be used about the Moon.
// Positions in metres, times as seconds since each property's epoch (UTC ISO 8601, "Z").
//
// Sampling: every property is sampled on the run's grid (RunSpan: start, step, duration);
// `lnss export` defaults to one day at the scene's step (60 s: ~4 MB for 31 GPS satellites and
// one LNSS). Positions use LAGRANGE interpolation of degree 5 (at 60 s, < 1 mm between samples
// for GPS and the paper's lunar orbits). The GNSS position drawn is the geometric one at the
// epoch (what `lnss ephemeris` prints); the visibility stage's line starts at the transmission
// time, 1.3 s earlier (a few km, invisible at this scale).
//
// Line-of-sight intervals (from the observation, pipeline::observe): the timeline's rows are
// the unblocked lines at each grid epoch; epoch i stands for [t_i - step/2, t_i + step/2]
// (clipped to the span), so a run of unblocked epochs i..j is shown on
// [t_i - step/2, t_j + step/2] and hidden elsewhere (show intervals cover the whole span: an
// undefined show would mean "shown" to Cesium). The colour of an epoch's half-step is the bin of
// its C/N0 relative to the receiver's threshold for the satellite's system (cn0Bin).
//
//   const pipeline::Environment env(s);
//   const pipeline::BodyShapes bodies = pipeline::buildBodyShapes(s);
//   const czml::Export e = czml::exportScene(env, bodies, span, {});
//   czml::writeCzml(e.document, "out/export");   // out/export/scene.czml
//   czml::writeViewer("out/export", czml::findViewerAssets(), textures);  // index.html, Cesium/
#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "lnss/pipeline/body_shapes.hpp"
#include "lnss/pipeline/environment.hpp"
#include "lnss/pipeline/observe.hpp"

namespace lnss::czml {

//! The C/N0 bins that colour a line of sight, relative to the tracking threshold thr:
//! 0: below thr (unblocked, not trackable), 1: [thr, thr + 5), 2: [thr + 5, thr + 10), 3: >= thr + 10.
inline constexpr double kCn0BinWidth_db = 5.0;
int cn0Bin(double cn0_dbhz, double threshold_dbhz);
//! The RGBA colour of each bin (red, amber, green, cyan) and of the LNSS paths (magenta).
inline constexpr std::array<std::array<int, 4>, 4> kCn0BinRgba = {{{255, 64, 64, 255}, {255, 190, 0, 255},
                                                                   {64, 255, 64, 255}, {0, 220, 255, 255}}};
inline constexpr std::array<int, 4> kLnssPathRgba = {255, 0, 255, 255};
inline constexpr int kInterpolationDegree = 5;  //!< LAGRANGE degree of every sampled position

//! The id of the line-of-sight polyline from a GNSS satellite to an LNSS satellite.
std::string losId(const std::string& gnss_id, const std::string& lnss_name);

struct ExportSettings {
  std::vector<std::string> satellites;  //!< LNSS satellites (exact scene names); empty: all of the scene
  pipeline::OcclusionEngine engine = pipeline::OcclusionEngine::Embree;
  //! A caller's geometry covering the span (a study's own): no second set of tables and
  //! occluder; null: built for the span with `engine`.
  const pipeline::SharedGeometry* geometry = nullptr;
  //! A caller's trajectories by satellite name, covering the span (a study's own): the viewer
  //! shows the orbits the study ran; null, or a name missing: propagateOver the span.
  const std::map<std::string, orbit::Trajectory>* trajectories = nullptr;
};

//! One LNSS satellite's products: what the CZML shows of it.
struct SatelliteProducts {
  std::string name;
  const orbit::Trajectory* trajectory = nullptr;     //!< MoonInertial, covering the span
  const pipeline::Observation* observation = nullptr;  //!< on the span's grid
};

/*! The CZML document (a JSON array of packets, the document packet first) of the GNSS
 *  constellation, the Earth, the Moon and these LNSS satellites with their lines of sight,
 *  sampled on the span's grid. The observations must be on that grid (observe(..., span)). */
nlohmann::json buildCzml(const pipeline::Environment& env, const pipeline::RunSpan& span,
                         const std::vector<SatelliteProducts>& satellites);

struct Export {
  nlohmann::json document;  //!< the CZML
  nlohmann::json summary;   //!< satellites, epochs, packets, lines, stage times
};

/*! Runs the pipeline for the CZML: the shared geometry (or the settings'), then per LNSS
 *  satellite propagateOver (or the settings' trajectory) and observe on `span` (the same
 *  functions as `lnss visibility`), and buildCzml. Throws
 *  InputError (field "satellite") for a name not in the scene. */
Export exportScene(const pipeline::Environment& env, const pipeline::BodyShapes& bodies, const pipeline::RunSpan& span,
                   const ExportSettings& settings);

//! DIR/scene.czml (compact JSON, one packet per line), written atomically; creates DIR.
//! Returns its size [bytes].
std::uintmax_t writeCzml(const nlohmann::json& document, const std::filesystem::path& dir);

// ---- the offline viewer ----------------------------------------------------------------------

//! Where the viewer's files are: the page (web/viewer: index.html, viewer.js) and CesiumJS's
//! build (web/node_modules/cesium/Build/Cesium after `npm ci --prefix web`).
struct ViewerAssets {
  std::filesystem::path page_dir;
  std::filesystem::path cesium_dir;  //!< empty when the npm install has not been done
};
/*! Looks for web/ in $LNSS_WEB_DIR, then beside the running binary (build/bin/../../web), then
 *  in `source_dir`/web. Throws Error naming the places tried when no web/viewer is found;
 *  cesium_dir is empty (not an error) when Cesium's build is missing. */
ViewerAssets findViewerAssets(const std::filesystem::path& source_dir);

struct ViewerTextures {
  std::filesystem::path moon;   //!< equirectangular lunar map (JPEG), the globe's imagery
  std::filesystem::path earth;  //!< equirectangular Earth map (JPEG), the Earth ellipsoid's material
};

/*! DIR/index.html, DIR/viewer.js, DIR/moon.jpg, DIR/earth.jpg and DIR/Cesium/ (hard links to
 *  the npm build where the file system allows, else copies: ~12 MB) beside DIR/scene.czml.
 *  Throws Error when Cesium's build is missing and `require_cesium`; otherwise writes the page
 *  without it and returns false. Returns whether Cesium is in place. */
bool writeViewer(const std::filesystem::path& dir, const ViewerAssets& assets, const ViewerTextures& textures,
                 bool require_cesium);

}  // namespace lnss::czml
