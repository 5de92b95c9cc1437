// lnss/context/context.hpp — everything a run needs, built once from a scene.
//
// Concept (ANISE's Almanac, Orekit's DataContext, without a global): a Context owns the
// ephemeris backend, the frame service, the GPS constellation and the LNSS orbits of one
// scene. It is built from validated SceneSettings, passed by const&, never a singleton, and
// it records every file it loaded with its SHA-256, so each output can say where it came from.
//
//   scene::SceneSettings s = scene::loadScene("scenes/paper.toml");
//   Context ctx(s);
//   StateVector g13 = ctx.satelliteState("G13", t, FrameId::GCRF);
//   StateVector elfo = ctx.satelliteState("ELFO", t, FrameId::MoonInertial);
//   nlohmann::json prov = ctx.provenance();     // files, checksums, models
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "lnss/ephem/central_bodies.hpp"
#include "lnss/ephem/ephemeris.hpp"
#include "lnss/frames/frames.hpp"
#include "lnss/gnss/orbit_provider.hpp"
#include "lnss/gnss/satellite_catalog.hpp"
#include "lnss/link/link_budget.hpp"
#include "lnss/orbit/gravity_field.hpp"
#include "lnss/orbit/lunar_force_model.hpp"
#include "lnss/orbit/propagator.hpp"
#include "lnss/orbit/trajectory.hpp"
#include "lnss/scene/scene.hpp"
#include "lnss/shapes/mesh.hpp"
#include "lnss/shapes/occluder.hpp"

namespace lnss {

struct LoadedFile {
  std::string role;    //!< e.g. "scene", "constellation", "satellite_catalog"
  std::string path;
  std::string sha256;  //!< hex
  std::uintmax_t size_bytes = 0;
};

//! SHA-256 of a file (hex); throws InputError if it cannot be read.
std::string sha256File(const std::string& path);

struct GpsSatellite {
  int prn = 0;
  int svn = 0;
  gnss::GpsBlock block = gnss::GpsBlock::Unknown;
  std::string name;
  std::string id() const;  //!< "G01".."G32"
};

class Context {
 public:
  explicit Context(const scene::SceneSettings& scene);
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  const scene::SceneSettings& scene() const { return scene_; }
  const Ephemeris& ephemeris() const { return *ephemeris_; }
  const FrameService& frames() const { return *frames_; }
  const gnss::GpsOrbitProvider& gpsOrbits() const { return *gps_orbits_; }
  const std::vector<GpsSatellite>& gps() const { return gps_; }
  const std::vector<LoadedFile>& loadedFiles() const { return files_; }
  //! The Earth and Moon meshes of [shapes], built (or read) and CGAL-checked at load.
  const shapes::TriangleMesh& earthMesh() const { return earth_mesh_; }
  const shapes::TriangleMesh& moonMesh() const { return moon_mesh_; }
  //! What the CGAL checks repaired, per body (empty: clean).
  const std::vector<std::string>& meshRepairs() const { return mesh_repairs_; }
  enum class OcclusionEngine { Analytic, Embree, Cgal };
  //! A line-of-sight engine on this scene's bodies (analytic: the ellipsoid and sphere).
  std::unique_ptr<shapes::Occluder> makeOccluder(OcclusionEngine engine) const;
  //! The link budget of [receiver] and [gps_antennas] (built-in block model unless the scene
  //! names one), built at load so that bad antenna files fail before any run.
  const link::LinkBudget& linkBudget() const { return *link_; }
  //! The lunar gravity field the numerical propagation uses (already truncated).
  const orbit::GravityField& gravity() const { return gravity_; }

  //! A GPS satellite ("G01".."G32") or an LNSS satellite of the scene, in `frame`.
  //! Throws InputError (field "satellite") for an unknown name.
  StateVector satelliteState(const std::string& name, const Epoch& t, FrameId frame) const;
  StateVector gpsState(int prn, const Epoch& t, FrameId frame) const;
  //! One LNSS state (propagates from the orbit's epoch to t; designs the NRHO first).
  StateVector lnssState(const scene::LnssOrbitSettings& orbit, const Epoch& t, FrameId frame) const;
  /*! The LNSS satellite's trajectory (MoonInertial) sampled every `step` over [start, stop],
   *  from the scene's [propagation] settings: numerical (lunar gravity field + Earth/Sun
   *  third bodies), or two-body; an "nrho" orbit is designed (CR3BP continuation, then
   *  ephemeris-model multiple shooting) and flown in the model it was corrected in.
   *  Seconds of work for 61 days: build it once and keep it (nothing is cached here). */
  orbit::Trajectory lnssTrajectory(const scene::LnssOrbitSettings& orbit, const Epoch& start,
                                   const Epoch& stop, const Duration& step) const;
  //! The orbit's initial state in MoonInertial at its own epoch (Keplerian elements refer to
  //! their frame's axes frozen at that epoch).
  PosVel initialMci(const scene::LnssOrbitSettings& orbit) const;
  //! A one-line description of how `orbit` is propagated, for provenance.
  std::string lnssModel(const scene::LnssOrbitSettings& orbit) const;
  orbit::ForceModelSettings forceModelSettings() const;
  orbit::PropagatorSettings propagatorSettings() const;
  //! A body (Sun, Earth, Moon) relative to center, ICRF axes.
  PosVel bodyState(Body target, Body center, const Epoch& t) const {
    return ephemeris_->state(target, center, t);
  }
  //! Files, checksums, models and settings that made this context (for every output).
  nlohmann::json provenance() const;

 private:
  void record(const std::string& role, const std::filesystem::path& path);
  //! An "oem" orbit's trajectory, converted to MoonInertial.
  orbit::Trajectory oemTrajectory(const scene::LnssOrbitSettings& orbit) const;
  //! Numerical propagation of x from `from` to `to` with the scene's force model.
  PosVel moveTo(const PosVel& x, const Epoch& from, const Epoch& to) const;
  scene::SceneSettings scene_;
  std::unique_ptr<Ephemeris> ephemeris_;
  std::unique_ptr<EphemerisBodyStates> body_states_;
  std::unique_ptr<FrameService> frames_;
  std::unique_ptr<gnss::GpsOrbitProvider> gps_orbits_;
  std::vector<GpsSatellite> gps_;
  std::vector<LoadedFile> files_;
  std::string constellation_model_;
  orbit::GravityField gravity_;  //!< the lunar field of [propagation], read and truncated once
  shapes::TriangleMesh earth_mesh_, moon_mesh_;
  std::vector<std::string> mesh_repairs_;
  std::unique_ptr<link::LinkBudget> link_;
};

}  // namespace lnss
