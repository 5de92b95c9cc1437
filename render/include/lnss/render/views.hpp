// lnss/render/views.hpp — what to draw of a scene: the views of `lnss render` and the study.
//
// The drawing layer (figures.hpp, renderer.hpp) takes plain data; a view computes that data from
// the pipeline (states, poses, lines of sight exactly as `lnss visibility` evaluates them) in one
// common frame:
//   Snapshot      GCRF: Earth, Moon, the LNSS and its orbit, every GPS line of sight coloured by
//                 C/N0, blocked ones dashed with the blocking body;
//   Lnss          the view from the LNSS toward the Earth with each GPS satellite's beam;
//   Orbits        every LNSS orbit of the scene about the Moon (Moon-inertial), one period each;
//   NrhoRotating  one NRHO revolution in the Earth-Moon rotating frame;
//   GpsShell      the GPS constellation about the Earth over 12 h.
//
//   SceneViews views(env, bodies, {});
//   views.prepare(View::Snapshot, "ELFO", t0, t0);
//   Image img = renderFigure(renderer, font, views.figure(View::Snapshot, t0));
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "lnss/pipeline/body_shapes.hpp"
#include "lnss/pipeline/environment.hpp"
#include "lnss/render/figures.hpp"
#include "lnss/visibility/visibility.hpp"

namespace lnss::render {

enum class View { Snapshot, Lnss, Orbits, NrhoRotating, GpsShell };
//! "snapshot", "lnss", "orbits", "nrho-rotating", "gps-shell" (UsageError otherwise).
View viewFromString(std::string_view name);
std::string_view toString(View view);

inline constexpr const char* kDefaultEarthTexture = "/usr/share/xplanet/images/earth.jpg";       // xplanet-images
inline constexpr const char* kDefaultMoonTexture = "/usr/share/openuniverse/textures/moon.jpg";  // openuniverse-common

struct ViewSettings {
  int width_px = 1920, height_px = 1080;
  std::string earth_texture = kDefaultEarthTexture;  //!< equirectangular map, or "none" (shaded)
  std::string moon_texture = kDefaultMoonTexture;
  //! GPS beam edges drawn in the LNSS view [deg]; < 0: the nulls of each block's transmit pattern
  //! in the scene's link budget (link::beamEdges).
  double main_lobe_deg = -1.0, side_lobe_deg = -1.0;
};

//! The LNSS satellite a view draws: `satellite` as typed (scene::resolveLnss), else the first
//! NRHO for NrhoRotating, else the scene's first. InputError when there is none to draw.
const scene::LnssSatellite& viewSatellite(const scene::SceneSettings& scene, View view, const std::string& satellite);

/*! The views of one scene, for a run of pictures (a time-lapse, the study's renders): the
 *  trajectories (one period around the pictures' span) and the lines of sight of the chosen LNSS
 *  are built once per prepare() and reused by every figure. */
class SceneViews {
 public:
  //! `shared_tracks` (optional): trajectories to take where they cover what a picture needs;
  //! `shared_occluder` (optional): an occluder on the same `bodies` (the study's), used instead
  //! of building one (its Embree scenes and CGAL trees took 0.8 s of the study's renders).
  SceneViews(const pipeline::Environment& env, const pipeline::BodyShapes& bodies, ViewSettings settings,
             const std::map<std::string, orbit::Trajectory>* shared_tracks = nullptr,
             const shapes::Occluder* shared_occluder = nullptr);
  ~SceneViews();
  /*! Pictures of `view` of `satellite` at epochs in [first, last] follow. Loads the textures the
   *  view needs (InputError naming the option for a missing map). InputError (field "--utc")
   *  when the span is not inside the scene's. */
  void prepare(View view, const scene::LnssSatellite& satellite, const Epoch& first, const Epoch& last);
  //! The figure of the prepared view at t (within the prepared span).
  Figure figure(const Epoch& t);
  //! Counts of the last snapshot's lines of sight (clear above/below threshold, blocked by the
  //! Earth/Moon, behind the GPS antenna); null before any.
  const nlohmann::json& lastLines() const { return lines_; }

 private:
  Figure snapshot(const Epoch& t, bool lnss_only);
  Figure orbits(const Epoch& t);
  Figure nrhoRotating(const Epoch& t);
  Figure gpsShell(const Epoch& t);
  double periodOf(const scene::LnssSatellite& o) const;
  //! The orbit's MoonInertial trajectory over [first - period, last + period] within the scene.
  const orbit::Trajectory& track(const scene::LnssSatellite& o);
  std::vector<Eigen::Vector3d> sample(const scene::LnssSatellite& o, const Epoch& a, const Epoch& b, int n);
  shapes::BodyPose pose(const shapes::TriangleMesh& mesh, FrameId common, const Epoch& t, const Eigen::Vector3d& centre) const;
  const Texture* earthTex() const { return earth_texture_ ? &*earth_texture_ : nullptr; }
  const Texture* moonTex() const { return moon_texture_ ? &*moon_texture_ : nullptr; }

  const pipeline::Environment& env_;
  const pipeline::BodyShapes& bodies_;
  ViewSettings settings_;
  const std::map<std::string, orbit::Trajectory>* shared_tracks_;
  View view_ = View::Snapshot;
  const scene::LnssSatellite* orbit_ = nullptr;
  Epoch first_, last_;
  std::optional<Texture> earth_texture_, moon_texture_;
  bool earth_loaded_ = false, moon_loaded_ = false;
  std::unique_ptr<shapes::Occluder> own_occluder_;
  const shapes::Occluder* occluder_ = nullptr;  //!< own_occluder_ or the shared one
  std::map<std::string, orbit::Trajectory> tracks_;
  std::shared_ptr<const visibility::SharedTables> vis_tables_;
  std::optional<visibility::VisibilityModel> vis_;  //!< lines of sight + C/N0 of the chosen LNSS
  nlohmann::json lines_ = nullptr;
};

/*! The study's pictures at the scene's start into `dir`: orbits.png, nrho_rotating.png (if the
 *  scene has an NRHO), gps_shell.png and snapshot_<ORBIT>.png for each of `orbits` (empty: every
 *  LNSS of the scene). Returns the files written; a picture that fails is reported on stderr and
 *  left out. `env` / `bodies` / `tracks` / `occluder` (optional): the study's own, used instead of building
 *  and propagating again when they cover what a picture needs (a study shorter than 8 days
 *  draws in an 8-day environment of its own, so that whole orbits fit). */
std::vector<std::filesystem::path> writeStudyRenders(const scene::SceneSettings& scene, const std::vector<std::string>& orbits,
                                                     const std::filesystem::path& dir, int width_px, int height_px,
                                                     const pipeline::Environment* env = nullptr,
                                                     const pipeline::BodyShapes* bodies = nullptr,
                                                     const std::map<std::string, orbit::Trajectory>* tracks = nullptr,
                                                     const shapes::Occluder* occluder = nullptr);

}  // namespace lnss::render
