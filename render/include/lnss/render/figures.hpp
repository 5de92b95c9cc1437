// lnss/render/figures.hpp — the study's pictures, from plain data: visibility snapshots, the view
// from the LNSS toward Earth, and orbit plots (Moon-inertial, Earth-Moon rotating, GPS shell).
//
// A Figure is a scene, its panels and its overlay, ready for Renderer::render; it owns the coarse
// proxy meshes it adds (see BodyItem::far_mesh). The caller (cli/render_command.cpp) computes
// every state in one common frame and the blocking of each line of sight; nothing here knows
// about scenes, ephemerides or occluders.
//
//   SnapshotData d = ...;                        // bodies, LNSS, GPS, lines of sight
//   Figure f = snapshotFigure(d, 1920, 1080);
//   Image img = renderer.render(f.scene, f.panels, f.overlay, font);
#pragma once

#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "lnss/render/renderer.hpp"

namespace lnss::render {

struct Figure {
  Scene3D scene;
  std::vector<Panel> panels;
  Overlay overlay;
  std::vector<std::unique_ptr<shapes::TriangleMesh>> owned;  //!< proxies the scene points to
};

inline Image renderFigure(Renderer& r, const Font& font, const Figure& f) {
  return r.render(f.scene, f.panels, f.overlay, font);
}

//! One GPS -> LNSS line of sight at the snapshot epoch (common frame, metres).
struct SightLine {
  std::string prn;  //!< "G01".."G32"
  Eigen::Vector3d gps_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d lnss_m = Eigen::Vector3d::Zero();
  shapes::Blocker blocker = shapes::Blocker::None;
  double cn0_dbhz = std::numeric_limits<double>::quiet_NaN();  //!< NaN: unknown (neutral colour)
  //! More than 90 deg off the GPS boresight: the signal would leave through the satellite's own
  //! bus (no Earth/Moon test needed); drawn as blocked.
  bool behind_gps_antenna = false;
  double main_lobe_deg = 0.0, side_lobe_deg = 0.0;  //!< this transmitter's beam (0: SnapshotData's)
};

struct SnapshotData {
  std::string title;                       //!< e.g. "ELFO  2025-11-09T00:00:00 UTC"
  std::vector<std::string> notes;          //!< bottom-right small print (frame, models)
  const shapes::TriangleMesh* earth_mesh = nullptr;
  const shapes::TriangleMesh* moon_mesh = nullptr;
  shapes::BodyPose earth_pose, moon_pose;  //!< body-fixed -> common frame
  const Texture* earth_texture = nullptr;  //!< null: shaded
  const Texture* moon_texture = nullptr;
  Eigen::Vector3d sun_direction = Eigen::Vector3d::UnitX();
  std::string lnss_name;
  Eigen::Vector3d lnss_m = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> lnss_track_m;  //!< its orbit around the epoch (may be empty)
  std::vector<SightLine> lines;               //!< one per GPS satellite
  double cn0_min_dbhz = 5.0, cn0_max_dbhz = 45.0;  //!< colour bar range
  double cn0_threshold_dbhz = std::numeric_limits<double>::quiet_NaN();  //!< tracking threshold (NaN: none)
  //! GPS transmit beam half-angles drawn in the view from the LNSS (0: not drawn): the main
  //! lobe and the outer edge of the first side lobes, off the boresight (Earth centre).
  double main_lobe_deg = 0.0, side_lobe_deg = 0.0;
  std::string beam_note;  //!< where the beam angles come from (legend)
};

//! Four panels: the Earth-Moon system, the Earth with the GPS shell, the Moon with the LNSS, the
//! view from the LNSS toward Earth; legend (blocking bodies named) and, when any C/N0 is known,
//! a colour bar.
Figure snapshotFigure(const SnapshotData& d, int width, int height);
//! Only the view from the LNSS toward Earth (beams reaching past the limb), with the legend.
Figure lnssViewFigure(const SnapshotData& d, int width, int height);

struct OrbitTrack {
  std::string name;
  std::vector<Eigen::Vector3d> points_m;
  Rgba colour;
};

struct OrbitPlot {
  std::string title;
  std::vector<std::string> notes;
  const shapes::TriangleMesh* body_mesh = nullptr;  //!< the central body (at body_pose)
  shapes::BodyPose body_pose;
  const Texture* body_texture = nullptr;
  Rgba body_colour{0.6f, 0.6f, 0.6f, 1.0f};
  Eigen::Vector3d sun_direction = Eigen::Vector3d::UnitX();
  std::vector<OrbitTrack> tracks;
  std::vector<Marker> markers;        //!< e.g. satellites at the epoch
  std::vector<Polyline> extra_lines;  //!< e.g. "to Earth" direction
  std::array<std::string, 3> axis_names = {"x [km]", "y [km]", "z [km]"};
  double azimuth_deg = -50.0, elevation_deg = 25.0;  //!< viewing direction (from +x towards +y, up)
  //! Names of tracks for a second, zoomed panel (empty: one panel).
  std::vector<std::string> zoom_tracks;
};

//! The orbit plot: orthographic, axes in km at the body centre, scale bar, one legend row per track.
Figure orbitFigure(const OrbitPlot& p, int width, int height);

//! One value draped on a body: a disc of `radius_rad` (great-circle angle) around lat/lon.
struct DrapeSample {
  double lat_rad = 0.0, lon_rad = 0.0, radius_rad = 0.0, value = 0.0;
};
/*! An equirectangular map (width x width/2, row 0 north, column 0 at -180°: the renderer's
 *  convention) of `samples` on colourMap((value - lo) / (hi - lo)): each texel takes the nearest
 *  sample whose disc holds it; elsewhere the `base` map (its luminance, any size; null: grey).
 *  Inside the discs a fifth of the base's luminance is kept, so the relief still shows. */
Texture drapeTexture(std::span<const DrapeSample> samples, double lo, double hi, const Texture* base, int width);

//! Colour of a line of sight: C/N0 on the colour map, neutral when unknown, grey when blocked.
Rgba sightColour(const SightLine& s, double cn0_min_dbhz, double cn0_max_dbhz);

}  // namespace lnss::render
