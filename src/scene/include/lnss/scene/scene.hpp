// lnss/scene/scene.hpp — the scenario file (TOML) and the plain settings it yields.
//
// A scene declares every input of a run; nothing else is read. The loader checks it against
// the schema below before anything is computed: unknown keys, wrong types, missing fields and
// out-of-range values are InputErrors naming the file, the line and the dotted field path.
// Relative paths resolve against the scene file's folder, then against each --data-dir.
//
//   SceneSettings s = loadScene("scenes/paper.toml");
//   s.validate();                       // loadScene already did; cheap to repeat
//   Epoch t0 = s.scenario.start;
//
// Schema (version 1); units are in the key names:
//   schema_version = 1
//   [scenario]       name, start (ISO 8601, optional scale suffix, default UTC),
//                    duration_days, step_s
//   [ephemeris]      backend = "swisseph" (default: DE431, the files of Debian's
//                    swe-basic-data) | "erfa" (analytic, no files), swiss_ephemeris_dir
//   [earth_orientation] ut1_minus_utc_s, xp_arcsec, yp_arcsec       (all optional, 0)
//   [constellation]  source = "tle" | "yuma" | "sem" | "sp3" | "rinex", file,
//                    satellite_catalog (tle: PRN/SVN/block table), healthy_only,
//                    exclude_prns = [..], expected_count (optional check),
//                    systems = ["GPS"] (default) | ["GPS", "Galileo"] (not yuma/sem)
//   [propagation]    model = "numerical" | "two-body", gravity_file, gravity_degree,
//                    gravity_order, earth_third_body, sun_third_body,
//                    solar_radiation_pressure, srp_area_m2, mass_kg, reflectivity_cr,
//                    abs_tol_m, rel_tol, output_step_s, integrator = "auto" | "rkf78" |
//                    "abm", abm_step_s                                    (all optional)
//   [shapes]         earth_grazing_altitude_km, earth_mesh_level, moon = "sphere" | "dem" |
//                    "mesh", moon_mesh_level, moon_dem (PDS3 .LBL, or an array: a global
//                    grid and polar stereographic caps), moon_dem_decimation,
//                    moon_mesh (OBJ/PLY/STL/glTF), moon_mesh_units = "m" | "km",
//                    moon_mesh_frame = "MoonME" | "MoonPA"                (all optional)
//   [error_model]    name = "paper" | "gps" | "ephemeris" | "relativity-ignored" |
//                    "realistic", gps_sigma_m, gps_tau_s, lnss_position_sigma_m,
//                    lnss_position_tau_s, relativity = "not-simulated" | "ignored" |
//                    "modelled", correlated_handling = "consider" | "white",
//                    clock_states = 2 | 3          (all optional; timing/error_model.hpp)
//   [[lnss]]         name, orbit = "keplerian" | "cartesian" | "nrho", center = "moon",
//     keplerian:     frame (reference plane: "MoonME", "MoonPA", "MoonInertial"),
//                    semi_major_axis_km | altitude_km, eccentricity, inclination_deg,
//                    raan_deg, arg_periapsis_deg, mean_anomaly_deg, epoch (default start)
//     cartesian:     frame, epoch, position_km = [x,y,z], velocity_kmps = [vx,vy,vz]
//     nrho:          as cartesian (the state that phases the design) + perilune_radius_km,
//                    hold_period_band (bool: every period in 6.8-7.2 d, phase not anchored)
//     oem:           file (CCSDS OEM 2.0 KVN), object_name (optional if it holds one object)
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "lnss/frames/frames.hpp"
#include "lnss/time/epoch.hpp"
#include "lnss/link/link_budget.hpp"
#include "lnss/timing/error_model.hpp"

namespace lnss::scene {

struct ScenarioSettings {
  std::string name;
  Epoch start;
  Duration duration;
  Duration step;
  Epoch stop() const { return start + duration; }
};

struct EphemerisChoice {
  //! SwissEph by default (issue 14: DE431 to ~2 m on the Moon, where ERFA's Moon98 is 15 km off;
  //! tests/data/ephem/README.md); Erfa is the no-files fallback.
  enum class Backend { Erfa, SwissEph } backend = Backend::SwissEph;
  //! Debian swe-basic-data's folder (SwissEphemeris::kDefaultDirectory).
  std::filesystem::path swiss_ephemeris_dir = "/usr/share/libswe/ephe";
};

struct ConstellationSettings {
  enum class Source { Tle, Yuma, Sem, Sp3, Rinex } source = Source::Tle;
  std::filesystem::path file;               //!< resolved, existing
  std::filesystem::path satellite_catalog;  //!< PRN/SVN/block table (TLE source), may be empty
  bool healthy_only = true;
  std::vector<int> exclude_prns;
  std::optional<int> expected_count;        //!< if set, the built constellation must match
  //! Navigation systems: GPS (the transmitters of the pipeline), and Galileo from the same TLE
  //! file + catalogue, RINEX 3 file or SP3 file: states only so far (lnss ephemeris E11),
  //! not yet transmitters in the visibility stage.
  bool galileo = false;
};

//! How LNSS orbits are propagated ([propagation]); maps onto lnss::orbit settings.
struct PropagationChoice {
  enum class Model { Numerical, TwoBody } model = Model::Numerical;
  std::filesystem::path gravity_file;  //!< empty: the built-in lunar field
  std::optional<int> gravity_degree;   //!< empty: the built-in default
  std::optional<int> gravity_order;
  bool earth_third_body = true;
  bool sun_third_body = true;
  bool solar_radiation_pressure = false;
  double srp_area_m2 = 1.0;            //!< [m^2]
  double mass_kg = 100.0;              //!< [kg]
  double reflectivity_cr = 1.3;        //!< [-]
  //! lnss::orbit::Integrator: auto = ABM for near-circular orbits, else RKF7(8) (propagator.hpp).
  enum class Integrator { Auto, Rkf78, Abm } integrator = Integrator::Auto;
  double abs_tol_m = 1e-5;             //!< [m] RKF7(8) tolerance (1e-5: LLO extremes within 1 m of 1e-7)
  double rel_tol = 1e-12;              //!< [-] RKF7(8) relative tolerance
  double abm_step_s = 0.0;             //!< [s] ABM step bound; 0: from the orbit (propagator.hpp)
  Duration output_step = Duration::seconds(60.0);  //!< trajectory sampling
};

//! The body shapes for lines of sight ([shapes]); the context builds and CGAL-checks them.
struct ShapesChoice {
  double earth_grazing_altitude_m = 0.0;  //!< [m] atmosphere / ionosphere mask (inflation)
  int earth_mesh_level = 6;               //!< icosphere subdivision of the WGS84 ellipsoid
  enum class Moon { Sphere, Dem, Mesh } moon = Moon::Sphere;
  int moon_mesh_level = 6;                //!< icosphere subdivision of the 1737.4 km sphere
  //! PDS3 labels (.LBL): at most one global simple cylindrical grid and polar stereographic caps
  //! laid over it (or over the caps' reference sphere), shapes::DemSurface.
  std::vector<std::filesystem::path> moon_dem;
  int moon_dem_decimation = 2;            //!< every n-th DEM pixel
  std::filesystem::path moon_mesh;        //!< any mesh assimp reads (OBJ, PLY, STL, glTF/GLB)
  double moon_mesh_unit_m = 1.0;          //!< [m per file unit] (1000 for km)
  FrameId moon_mesh_frame = FrameId::MoonME;  //!< declared body-fixed axes of the mesh
};

//! The GPS transmit antennas ([gps_antennas]): the per-block model file (empty: the built-in
//! scenes/antennas/gps_l1_blocks.toml) and per-block pattern files that replace its shapes.
struct GpsAntennaChoice {
  std::filesystem::path model_file;
  struct Override {
    std::filesystem::path pattern_file;  //!< 1-D angle-gain table or 2-D grid (lnss/link/antenna.hpp)
    double offset_db = 0.0;              //!< added to the file's values (e.g. -GCF for directivity)
  };
  std::map<gnss::GpsBlock, Override> overrides;  //!< by block (GPS IIR, IIR-M, IIF, III; Galileo IOV, FOC)
  double tx_power_offset_db = 0.0;            //!< shifts every block's power (sensitivity)
};

//! A lunar-surface user ([[users]]): a named site (lunar mean-Earth latitude / longitude).
struct UserSite {
  std::string name;
  double lat_deg = 0.0, lon_deg = 0.0;
  double height_m = 2.0;              //!< [m] antenna above the surface (a rover mast)
  double elevation_mask_deg = 5.0;    //!< [deg]
};
//! A grid of users over a region ([user_grid]): rings every spacing_km (coverage::gridSites).
struct UserGrid {
  bool enabled = false;
  double lat_min_deg = -90.0, lat_max_deg = -80.0, lon_min_deg = 0.0, lon_max_deg = 360.0;
  double spacing_km = 30.0;
  double height_m = 2.0, elevation_mask_deg = 5.0;
};
//! How `lnss coverage` takes each LNSS satellite's UERE ([coverage]).
struct CoverageChoice {
  std::string clock = "CSAC";        //!< the LNSS clock of the timing run that gives each UERE
  int m = 5;                         //!< its update-rate multiple
  std::optional<double> uere_m;      //!< one UERE for every satellite instead of the timing runs
};

//! Keplerian elements about the Moon, referred to `frame`'s axes frozen at `epoch`.
struct KeplerianOrbit {
  FrameId frame = FrameId::MoonME;    //!< reference plane: MoonME, MoonPA or MoonInertial
  Epoch epoch;
  double semi_major_axis_m = 0.0;     //!< [m]
  double eccentricity = 0.0;          //!< [-]
  double inclination_rad = 0.0;       //!< [rad]
  double raan_rad = 0.0;              //!< [rad]
  double arg_periapsis_rad = 0.0;     //!< [rad]
  double mean_anomaly_rad = 0.0;      //!< [rad]
};

//! A Moon-centred Cartesian state in `frame` at `epoch`.
struct CartesianOrbit {
  FrameId frame = FrameId::EarthMoonRotating;
  Epoch epoch;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();    //!< [m]
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();  //!< [m/s]
};

//! The L2 southern NRHO, designed (CR3BP continuation, then ephemeris-model multiple shooting)
//! and phased on a Cartesian state.
struct NrhoOrbit {
  CartesianOrbit phase;               //!< the state that phases the design
  double perilune_radius_m = 4.5e6;   //!< [m]
  //! Hold every revolution's period in 6.8-7.2 d and perilune within 300 km of the target
  //! instead of anchoring at `phase` (it then only sets the phase guess; the design moves the
  //! perilunes, 2.4 d for the paper's; orbit::NrhoSettings::hold_bands).
  bool hold_period_band = false;
};

//! A trajectory from a CCSDS OEM file (STK, GMAT, Orekit...), by OBJECT_NAME.
struct OemOrbit {
  std::filesystem::path file;         //!< resolved, existing
  std::string object_name;            //!< OBJECT_NAME to take (empty: the only object)
};

//! How one LNSS satellite moves: one alternative per orbit kind of the scene schema. The only
//! switch on it is pipeline::makeLnssOrbit.
using OrbitSettings = std::variant<KeplerianOrbit, CartesianOrbit, NrhoOrbit, OemOrbit>;

//! An [[lnss]] table: a named LNSS satellite and its orbit.
struct LnssSatellite {
  std::string name;
  OrbitSettings orbit;
};

struct SceneSettings {
  std::filesystem::path file;  //!< the scene file itself
  int schema_version = 1;
  ScenarioSettings scenario;
  EphemerisChoice ephemeris;
  EopSettings earth_orientation;
  ConstellationSettings constellation;
  PropagationChoice propagation;
  ShapesChoice shapes;
  link::ReceiverSettings receiver;  //!< [receiver]; pattern_file resolved
  GpsAntennaChoice gps_antennas;    //!< [gps_antennas]
  GpsAntennaChoice galileo_antennas;  //!< [galileo_antennas] (IOV, FOC; only with Galileo)
  timing::ErrorModel error_model;   //!< [error_model]; "paper" when the table is absent
  int clock_states = 2;             //!< [error_model] clock_states: the timing filter's 2 or 3
  std::vector<LnssSatellite> lnss;
  std::vector<UserSite> users;      //!< [[users]]
  UserGrid user_grid;               //!< [user_grid]
  CoverageChoice coverage;          //!< [coverage]

  //! Collects every problem (not just the first) and throws one InputError listing them.
  void validate() const;
  //! The LNSS satellite of that exact name, or nullptr.
  const LnssSatellite* findLnss(std::string_view name) const;
  /*! The LNSS satellite a user means by `name`: the name compared case-insensitively, and
   *  "LNSS" (any case) for the scene's only LNSS satellite (DESIGN.md CLI contract). Throws
   *  InputError (field `field`) listing the scene's LNSS names when none matches. */
  const LnssSatellite& resolveLnss(std::string_view name, const std::string& field = "satellite") const;
};

//! Reads, schema-checks and validates a scene. `data_dirs` are extra folders searched for
//! relative paths after the scene's own folder.
SceneSettings loadScene(const std::filesystem::path& file,
                        const std::vector<std::filesystem::path>& data_dirs = {});
//! Same, from TOML text; `name` is used in messages and `base_dir` resolves relative paths.
SceneSettings parseScene(std::string_view toml_text, const std::string& name,
                         const std::filesystem::path& base_dir,
                         const std::vector<std::filesystem::path>& data_dirs = {});

}  // namespace lnss::scene
