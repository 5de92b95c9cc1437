#include "lnss/context/context.hpp"
#include "lnss/core/units.hpp"

#include <openssl/evp.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>

#include "lnss/core/constants.hpp"
#include "lnss/core/error.hpp"
#include "lnss/gnss/almanac.hpp"
#include "lnss/gnss/rinex_nav.hpp"
#include "lnss/gnss/sp3.hpp"
#include "lnss/gnss/tle.hpp"
#include "lnss/gnss/tle_constellation.hpp"
#include "lnss/orbit/kepler.hpp"
#include "lnss/orbit/nrho.hpp"
#include "lnss/orbit/oem.hpp"
#include "lnss/shapes/analytic_occluder.hpp"
#include "lnss/shapes/builders.hpp"
#include "lnss/shapes/cgal_occluder.hpp"
#include "lnss/shapes/dem.hpp"
#include "lnss/shapes/embree_occluder.hpp"
#include "lnss/shapes/mesh_check.hpp"
#include "lnss/shapes/mesh_io.hpp"

#ifndef LNSS_VERSION
#define LNSS_VERSION "0.0.0"
#endif

namespace lnss {
namespace {

// Provider wrapper that hides PRNs the scene excludes or that fail the health filter.
class FilteredOrbits final : public gnss::GpsOrbitProvider {
 public:
  FilteredOrbits(std::unique_ptr<gnss::GpsOrbitProvider> inner, std::vector<int> keep)
      : inner_(std::move(inner)), keep_(std::move(keep)) {}
  PosVel stateEcef(int prn, const Epoch& t) const override {
    require(prn);
    return inner_->stateEcef(prn, t);
  }
  void statesEcef(std::span<const int> prns, const Epoch& t, std::span<PosVel> out) const override {
    for (const int prn : prns) require(prn);
    inner_->statesEcef(prns, t, out);
  }
  std::vector<int> prns() const override { return keep_; }

 private:
  void require(int prn) const {
    if (!std::binary_search(keep_.begin(), keep_.end(), prn))
      throw CoverageError("the scene's GPS constellation", "G" + std::to_string(prn), "PRN excluded");
  }
  std::unique_ptr<gnss::GpsOrbitProvider> inner_;
  std::vector<int> keep_;
};

}  // namespace

std::string sha256File(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "a readable file", "cannot open it to checksum");
  EVP_MD_CTX* ctx = EVP_MD_CTX_new();
  EVP_DigestInit_ex(ctx, EVP_sha256(), nullptr);
  std::vector<char> buf(1 << 16);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    if (in.gcount() > 0) EVP_DigestUpdate(ctx, buf.data(), static_cast<std::size_t>(in.gcount()));
  }
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int n = 0;
  EVP_DigestFinal_ex(ctx, md, &n);
  EVP_MD_CTX_free(ctx);
  std::string hex;
  char b[3];
  for (unsigned int i = 0; i < n; ++i) {
    std::snprintf(b, sizeof b, "%02x", md[i]);
    hex += b;
  }
  return hex;
}

std::string GpsSatellite::id() const {
  char b[8];
  std::snprintf(b, sizeof b, "G%02d", prn);
  return b;
}

Context::~Context() = default;

void Context::record(const std::string& role, const std::filesystem::path& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  files_.push_back({role, path.string(), sha256File(path.string()), ec ? 0 : size});
}

Context::Context(const scene::SceneSettings& scene) : scene_(scene) {
  scene_.validate();
  if (!scene_.file.empty() && std::filesystem::is_regular_file(scene_.file)) record("scene", scene_.file);

  EphemerisSettings es;
  es.backend = scene_.ephemeris.backend == scene::EphemerisChoice::Backend::SwissEph
                   ? EphemerisSettings::Backend::SwissEph
                   : EphemerisSettings::Backend::Erfa;
  es.swiss_ephemeris_dir = scene_.ephemeris.swiss_ephemeris_dir.string();
  ephemeris_ = makeEphemeris(es);
  if (es.backend == EphemerisSettings::Backend::SwissEph) {
    for (const char* f : {"semo_18.se1", "sepl_18.se1"}) record("ephemeris", scene_.ephemeris.swiss_ephemeris_dir / f);
  }
  body_states_ = std::make_unique<EphemerisBodyStates>(*ephemeris_);
  frames_ = std::make_unique<FrameService>(*body_states_, scene_.earth_orientation);

  // ---- GPS constellation -------------------------------------------------------------------
  const scene::ConstellationSettings& cs = scene_.constellation;
  using Src = scene::ConstellationSettings::Source;
  const std::string file = cs.file.string();
  record("constellation", cs.file);
  std::map<int, GpsSatellite> sats;
  std::vector<gnss::CatalogEntry> catalog;
  if (!cs.satellite_catalog.empty()) {
    record("satellite_catalog", cs.satellite_catalog);
    catalog = gnss::readSatelliteCatalog(cs.satellite_catalog.string());
  }
  auto fromCatalog = [&](int prn, GpsSatellite& s) {
    for (const gnss::CatalogEntry& e : catalog) {
      if (e.prn == prn) {
        s.svn = s.svn ? s.svn : e.svn;
        if (s.block == gnss::GpsBlock::Unknown) s.block = e.block;
        if (s.name.empty()) s.name = e.name;
      }
    }
  };
  // Sources without block information (RINEX, SP3) take it from the catalogue, if any.
  auto adoptPrns = [&](const gnss::GpsOrbitProvider& p) {
    for (int prn : p.prns()) {
      GpsSatellite s{prn, 0, gnss::GpsBlock::Unknown, {}};
      fromCatalog(prn, s);
      sats[prn] = s;
    }
  };
  std::unique_ptr<gnss::GpsOrbitProvider> orbits;
  switch (cs.source) {
    case Src::Tle: {
      auto tle = std::make_unique<gnss::TleConstellation>(gnss::readTleFile(cs.file), catalog, scene_.earth_orientation);
      for (int prn : tle->prns()) {
        const gnss::CatalogEntry& e = tle->entry(prn);
        sats[prn] = {prn, e.svn, e.block, e.name};
      }
      orbits = std::move(tle);
      constellation_model_ = "TLE + SGP4/SDP4 (TEME -> ITRF via GMST82), propagated from each TLE epoch";
      break;
    }
    case Src::Yuma:
    case Src::Sem: {
      gnss::AlmanacReadOptions opt;
      opt.week_reference = scene_.scenario.start;
      opt.healthy_only = cs.healthy_only;
      auto recs = gnss::readAlmanac(file, cs.source == Src::Yuma ? gnss::AlmanacFormat::Yuma : gnss::AlmanacFormat::Sem, opt);
      for (const gnss::AlmanacRecord& r : recs) {
        GpsSatellite s{r.prn, r.svn, gnss::blockFromSemConfig(r.config_code), {}};
        fromCatalog(r.prn, s);
        sats[r.prn] = s;
      }
      orbits = std::make_unique<gnss::AlmanacConstellation>(std::move(recs));
      constellation_model_ = "GPS almanac, IS-GPS-200 Table 20-IV almanac orbit";
      break;
    }
    case Src::Rinex: {
      gnss::RinexNavFile nav = gnss::readRinexNav(file);
      gnss::BroadcastConstellationOptions opt;
      opt.healthy_only = cs.healthy_only;
      auto bc = std::make_unique<gnss::BroadcastConstellation>(std::move(nav.ephemerides), opt);
      adoptPrns(*bc);
      orbits = std::move(bc);
      constellation_model_ = "RINEX broadcast ephemeris, IS-GPS-200 Table 20-IV";
      break;
    }
    case Src::Sp3: {
      auto sp3 = std::make_unique<gnss::Sp3Table>(gnss::readSp3(file));
      adoptPrns(*sp3);
      orbits = std::move(sp3);
      constellation_model_ = "SP3 precise orbit, Lagrange interpolation";
      break;
    }
  }
  std::vector<int> keep;
  for (const auto& [prn, s] : sats) {
    if (std::find(cs.exclude_prns.begin(), cs.exclude_prns.end(), prn) != cs.exclude_prns.end()) continue;
    keep.push_back(prn);
    gps_.push_back(s);
  }
  if (cs.expected_count && static_cast<int>(gps_.size()) != *cs.expected_count) {
    throw InputError(scene_.file.string(), 0, "constellation.expected_count",
                     std::to_string(*cs.expected_count) + " GPS satellites",
                     "the constellation file gives " + std::to_string(gps_.size()));
  }
  gps_orbits_ = std::make_unique<FilteredOrbits>(std::move(orbits), std::move(keep));

  // ---- LNSS orbit inputs: read (and so check) every file before any long computation -----
  const orbit::ForceModelSettings fs = forceModelSettings();
  fs.validate();
  orbit::GravityField field = fs.gravity_file.empty() ? orbit::defaultLunarGravity()
                                                      : orbit::readGravityFile(fs.gravity_file);
  if (!fs.gravity_file.empty()) record("gravity_field", fs.gravity_file);
  if (fs.degree > field.degree || fs.order > field.order) {
    throw InputError(scene_.file.string(), 0, "propagation.gravity_degree",
                     "a degree/order the field has (" + std::to_string(field.degree) + "x" +
                         std::to_string(field.order) + ")",
                     "got " + std::to_string(fs.degree) + "x" + std::to_string(fs.order));
  }
  gravity_ = field.truncated(fs.degree, fs.order);
  // ---- body shapes: built or read, then checked (and repaired where possible) by CGAL ------
  const scene::ShapesChoice& sh = scene_.shapes;
  earth_mesh_ = shapes::tessellateEllipsoid(constants::kWgs84A_m, constants::kWgs84B_m, sh.earth_mesh_level,
                                            FrameId::ITRF, sh.earth_grazing_altitude_m);
  switch (sh.moon) {
    case scene::ShapesChoice::Moon::Sphere:
      moon_mesh_ = shapes::tessellateSphere(constants::kMoonMeanRadius_m, sh.moon_mesh_level, FrameId::MoonME);
      break;
    case scene::ShapesChoice::Moon::Dem: {
      record("moon_dem_label", sh.moon_dem);
      const shapes::Dem dem = shapes::readPds3Dem(sh.moon_dem);
      moon_mesh_ = shapes::demToMesh(dem, sh.moon_dem_decimation, FrameId::MoonME);
      break;
    }
    case scene::ShapesChoice::Moon::Mesh: {
      record("moon_mesh", sh.moon_mesh);
      shapes::MeshImportSettings mi;
      mi.unit_m = sh.moon_mesh_unit_m;
      mi.frame = sh.moon_mesh_frame;
      moon_mesh_ = shapes::importMesh(sh.moon_mesh, mi);
      break;
    }
  }
  for (auto [mesh, radius_m] : {std::pair{&earth_mesh_, constants::kWgs84A_m}, std::pair{&moon_mesh_, constants::kMoonMeanRadius_m}}) {
    const shapes::MeshReport rep = shapes::checkMesh(*mesh, /*repair=*/true, radius_m);
    for (const std::string& r : rep.repairs) mesh_repairs_.push_back(mesh->name + ": " + r);
  }

  // ---- link budget: GPS transmit antennas per block and the LNSS receiver -----------------
  const scene::GpsAntennaChoice& ga = scene_.gps_antennas;
  link::GpsTransmitters tx;
  if (ga.model_file.empty()) {
    tx = link::defaultGpsTransmitters();
  } else {
    record("gps_antenna_model", ga.model_file);
    tx = link::readGpsTransmitters(ga.model_file);
  }
  for (const auto& [block, o] : ga.overrides) {
    record("gps_antenna_pattern:" + std::string(gnss::toString(block)), o.pattern_file);
    const int idx = link::GpsTransmitters::blockIndex(block);
    tx.blocks[idx].pattern = link::readPatternFile(o.pattern_file, o.offset_db);
    tx.sources[idx] = o.pattern_file.string();
  }
  for (link::Transmitter& t : tx.blocks) t.tx_power_dbw += ga.tx_power_offset_db;
  const link::ReceiverSettings& rs = scene_.receiver;
  std::shared_ptr<const link::AntennaPattern> rx;
  if (!rs.pattern_file.empty()) {
    record("receiver_pattern", rs.pattern_file);
    rx = link::readPatternFile(rs.pattern_file);
  } else {
    rx = std::make_shared<link::ParabolicBeamPattern>(rs.boresight_gain_dbi, rs.beamwidth_3db_deg * units::kDegree,
                                                      rs.sidelobe_floor_dbi, scene_.file.string() + " [receiver]");
  }
  link_ = std::make_unique<link::LinkBudget>(std::move(tx), std::move(rx), rs);

  for (const scene::LnssOrbitSettings& o : scene_.lnss) {
    if (o.kind == scene::LnssOrbitSettings::Kind::Oem) {
      record("oem:" + o.name, o.oem_file);
      (void)oemTrajectory(o);  // parse and select now: a bad file fails here, exit 2
    }
  }
}

orbit::Trajectory Context::oemTrajectory(const scene::LnssOrbitSettings& o) const {
  const orbit::OemFile f = orbit::readOem(o.oem_file.string());
  std::vector<const orbit::OemSegment*> segs;
  std::string names;
  for (const orbit::OemSegment& seg : f.segments) {
    if (names.find(seg.metadata.object_name) == std::string::npos)
      names += (names.empty() ? "" : ", ") + seg.metadata.object_name;
    if (o.oem_object.empty() || seg.metadata.object_name == o.oem_object) segs.push_back(&seg);
  }
  const std::string where = scene_.file.string();
  if (segs.empty() || (o.oem_object.empty() && names.find(',') != std::string::npos)) {
    throw InputError(where, 0, "lnss.object_name",
                     "one OBJECT_NAME of " + o.oem_file.string() + ": " + names,
                     o.oem_object.empty() ? "the file holds several objects" : "got '" + o.oem_object + "'");
  }
  // Join the object's segments (in file order) into one MoonInertial table.
  std::vector<orbit::Trajectory::Node> nodes;
  for (const orbit::OemSegment* seg : segs) {
    const orbit::Trajectory t = seg->trajectory();
    for (const auto& n : t.nodes()) {
      const PosVel mci = frames_->convert(n.pv, t.frame(), FrameId::MoonInertial, n.epoch);
      if (!nodes.empty() && !(n.epoch > nodes.back().epoch)) continue;  // overlapping segments
      nodes.push_back({n.epoch, mci, {}});
    }
  }
  return orbit::Trajectory(FrameId::MoonInertial, std::move(nodes), {}, o.oem_file.string());
}

StateVector Context::gpsState(int prn, const Epoch& t, FrameId frame) const {
  const PosVel ecef = gps_orbits_->stateEcef(prn, t);
  return frames_->convert(StateVector{t, FrameId::ITRF, ecef}, frame);
}

std::unique_ptr<shapes::Occluder> Context::makeOccluder(OcclusionEngine engine) const {
  switch (engine) {
    case OcclusionEngine::Analytic: {
      shapes::AnalyticOccluderSettings a;
      a.earth_inflation_m = scene_.shapes.earth_grazing_altitude_m;
      return std::make_unique<shapes::AnalyticOccluder>(a);
    }
    case OcclusionEngine::Embree:
      return std::make_unique<shapes::EmbreeOccluder>(earth_mesh_, moon_mesh_, shapes::EmbreeOccluderSettings{});
    case OcclusionEngine::Cgal:
      return std::make_unique<shapes::CgalAabbOccluder>(earth_mesh_, moon_mesh_);
  }
  return nullptr;
}

orbit::ForceModelSettings Context::forceModelSettings() const {
  const scene::PropagationChoice& p = scene_.propagation;
  orbit::ForceModelSettings f;
  f.gravity_file = p.gravity_file;
  if (p.gravity_degree) f.degree = *p.gravity_degree;
  f.order = p.gravity_order.value_or(f.degree);
  f.earth = p.earth_third_body;
  f.sun = p.sun_third_body;
  f.srp = p.solar_radiation_pressure;
  f.srp_area_m2 = p.srp_area_m2;
  f.mass_kg = p.mass_kg;
  f.cr = p.reflectivity_cr;
  return f;
}

orbit::PropagatorSettings Context::propagatorSettings() const {
  orbit::PropagatorSettings ps;
  ps.abs_tol_m = scene_.propagation.abs_tol_m;
  ps.rel_tol = scene_.propagation.rel_tol;
  return ps;
}

PosVel Context::initialMci(const scene::LnssOrbitSettings& o) const {
  if (o.kind == scene::LnssOrbitSettings::Kind::Keplerian) {
    const orbit::KeplerElements k{o.semi_major_axis_m, o.eccentricity, o.inclination_rad,
                                  o.raan_rad, o.arg_periapsis_rad, o.mean_anomaly_rad};
    const PosVel in_plane = orbit::keplerToCartesian(k, constants::kMoonGm_m3ps2);
    // Elements refer to the reference frame's axes frozen at the epoch (an inertial frame).
    const Eigen::Matrix3d R = frames_->rotation(o.frame, FrameId::MoonInertial, o.epoch);
    return {R * in_plane.position_m, R * in_plane.velocity_mps};
  }
  return frames_->convert(PosVel{o.position_m, o.velocity_mps}, o.frame, FrameId::MoonInertial, o.epoch);
}

PosVel Context::moveTo(const PosVel& x, const Epoch& from, const Epoch& to) const {
  if (from == to) return x;
  if (scene_.propagation.model == scene::PropagationChoice::Model::TwoBody) {
    return orbit::propagateTwoBody(x, constants::kMoonGm_m3ps2, (to - from).toSeconds());
  }
  const Epoch lo = std::min(from, to), hi = std::max(from, to);
  const orbit::LunarForceModel force(forceModelSettings(), gravity_, *ephemeris_, lo, hi);
  const orbit::NumericalPropagator prop(force, propagatorSettings());
  return prop.propagateTo(x, (from - lo).toSeconds(), (to - lo).toSeconds());
}

namespace {

orbit::NrhoSettings nrhoSettings(const scene::LnssOrbitSettings& o, const Epoch& start,
                                 const Epoch& stop, const FrameService& frames) {
  orbit::NrhoSettings ns;
  ns.start = start;
  ns.span = stop - start;
  ns.perilune_radius_m = o.perilune_radius_m;
  ns.phase_reference = frames.convert(StateVector{o.epoch, o.frame, {o.position_m, o.velocity_mps}},
                                      FrameId::MoonInertial);
  if (o.hold_period_band) {  // the bands instead of the anchor (NrhoSettings::hold_bands)
    ns.hold_bands = true;
    ns.anchor_weight = 0.0;
  }
  return ns;
}

}  // namespace

orbit::Trajectory Context::lnssTrajectory(const scene::LnssOrbitSettings& o, const Epoch& start,
                                          const Epoch& stop, const Duration& step) const {
  if (!(stop > start)) throw Error("Context::lnssTrajectory: stop must follow start");
  std::vector<orbit::Trajectory::Node> nodes;
  const TimeGrid grid = TimeGrid::inclusive(start, stop, step);
  std::vector<Epoch> epochs;
  for (std::int64_t i = 0; i < grid.count; ++i) epochs.push_back(grid.at(i));
  if (epochs.back() != stop) epochs.push_back(stop);
  if (o.kind == scene::LnssOrbitSettings::Kind::Oem) {
    const orbit::Trajectory t = oemTrajectory(o);
    for (const Epoch& e : epochs) nodes.push_back({e, t.state(e), {}});  // CoverageError outside
  } else if (o.kind == scene::LnssOrbitSettings::Kind::Nrho) {
    const orbit::NrhoSettings ns = nrhoSettings(o, start, stop, *frames_);
    const orbit::NrhoSolution sol = orbit::designNrho(ns, *ephemeris_);
    const auto model = orbit::makeNrhoForceModel(ns, *ephemeris_);
    for (const StateVector& sv : orbit::sampleNrho(sol, *model, epochs)) nodes.push_back({sv.epoch, sv.pv, {}});
  } else if (scene_.propagation.model == scene::PropagationChoice::Model::TwoBody) {
    const PosVel x0 = initialMci(o);
    for (const Epoch& t : epochs)
      nodes.push_back({t, orbit::propagateTwoBody(x0, constants::kMoonGm_m3ps2, (t - o.epoch).toSeconds()), {}});
  } else {
    // The integrator lands a step on every output node, so a fine output grid would force
    // fine steps: integrate to nodes at most kNodeStep apart, keep the force model's
    // acceleration at each node, and interpolate with quintic Hermite (measured error at
    // 300 s nodes: 1.3-1.4 cm for the ELFO and the LLO, tests/orbit/oem).
    const Duration kNodeStep = Duration::seconds(300.0);
    const Duration node_step = step < kNodeStep ? kNodeStep : step;
    const PosVel x_start = moveTo(initialMci(o), o.epoch, start);
    const orbit::LunarForceModel force(forceModelSettings(), gravity_, *ephemeris_, start, stop);
    const orbit::NumericalPropagator prop(force, propagatorSettings());
    const orbit::PropagationResult r = prop.propagate(x_start, stop - start, node_step);
    for (const StateVector& sv : r.samples) {
      nodes.push_back({sv.epoch, sv.pv,
                       force.acceleration((sv.epoch - start).toSeconds(), sv.pv.position_m, sv.pv.velocity_mps)});
    }
    orbit::Trajectory dense(FrameId::MoonInertial, std::move(nodes), {}, o.name);
    return node_step == step ? dense : dense.resampled(step);
  }
  return orbit::Trajectory(FrameId::MoonInertial, std::move(nodes), {}, o.name);
}

namespace {
// The band NrhoSettings holds (its defaults), as the model string states it.
std::string heldBandText() {
  const orbit::NrhoSettings d;
  char b[96];
  std::snprintf(b, sizeof b, "; every period held in %.1f-%.1f d (phase not anchored)", d.min_period.toSeconds() / units::kDay,
                d.max_period.toSeconds() / units::kDay);
  return b;
}
}  // namespace

std::string Context::lnssModel(const scene::LnssOrbitSettings& o) const {
  if (o.kind == scene::LnssOrbitSettings::Kind::Oem) {
    return "CCSDS OEM " + o.oem_file.string() + " (its own interpolation)";
  }
  if (o.kind == scene::LnssOrbitSettings::Kind::Nrho) {
    return "L2 southern NRHO, perilune " + std::to_string(o.perilune_radius_m / 1e3) +
           " km: CR3BP continuation + ephemeris-model multiple shooting (Moon, Earth, Sun point masses)" +
           (o.hold_period_band ? heldBandText() : std::string());
  }
  if (scene_.propagation.model == scene::PropagationChoice::Model::TwoBody) {
    return "two-body (Moon point mass, GM 4902.800066 km^3/s^2)";
  }
  const orbit::ForceModelSettings f = forceModelSettings();
  std::string m = "RKF7(8) (Boost.Odeint) with lunar gravity " +
                  (f.gravity_file.empty() ? std::string("GL0660B (built-in)") : gravity_.name) +
                  " " + std::to_string(f.degree) + "x" + std::to_string(f.order);
  if (f.earth) m += " + Earth";
  if (f.sun) m += " + Sun";
  if (f.srp) m += " + SRP";
  return m;
}

StateVector Context::lnssState(const scene::LnssOrbitSettings& o, const Epoch& t, FrameId frame) const {
  PosVel mci;
  if (o.kind == scene::LnssOrbitSettings::Kind::Oem) {
    mci = oemTrajectory(o).state(t);
  } else if (o.kind == scene::LnssOrbitSettings::Kind::Nrho) {
    // Design over a short arc around t (the corrector needs a few revolutions).
    const Epoch start = t - Duration::days(1.0), stop = t + Duration::days(14.0);
    mci = lnssTrajectory(o, start, stop, Duration::hours(1.0)).state(t);
  } else {
    mci = moveTo(initialMci(o), o.epoch, t);
  }
  return frames_->convert(StateVector{t, FrameId::MoonInertial, mci}, frame);
}

StateVector Context::satelliteState(const std::string& name, const Epoch& t, FrameId frame) const {
  if (name.size() == 3 && name[0] == 'G' && std::isdigit(static_cast<unsigned char>(name[1])) &&
      std::isdigit(static_cast<unsigned char>(name[2]))) {
    const int prn = std::stoi(name.substr(1));
    for (const GpsSatellite& s : gps_)
      if (s.prn == prn) return gpsState(prn, t, frame);
  }
  if (const scene::LnssOrbitSettings* o = scene_.findLnss(name)) return lnssState(*o, t, frame);
  std::string known;
  for (const auto& o : scene_.lnss) known += (known.empty() ? "" : ", ") + o.name;
  for (const GpsSatellite& s : gps_) known += (known.empty() ? "" : ", ") + s.id();
  throw InputError(scene_.file.string(), 0, "satellite", "a satellite of the scene: " + known,
                   "got '" + name + "'");
}

nlohmann::json Context::provenance() const {
  nlohmann::json files = nlohmann::json::array();
  for (const LoadedFile& f : files_) {
    files.push_back({{"role", f.role}, {"path", f.path}, {"sha256", f.sha256}, {"size_bytes", f.size_bytes}});
  }
  const EopSettings& eop = scene_.earth_orientation;
  return {{"lnss_version", LNSS_VERSION},
          {"scene", scene_.file.string()},
          {"files", files},
          {"ephemeris", std::string(ephemeris_->name())},
          {"constellation", constellation_model_},
          {"shapes", {{"earth", earth_mesh_.name + ", " + std::to_string(earth_mesh_.size()) + " triangles"},
                      {"moon", moon_mesh_.name + ", " + std::to_string(moon_mesh_.size()) + " triangles"},
                      {"earth_grazing_altitude_m", scene_.shapes.earth_grazing_altitude_m},
                      {"mesh_repairs", mesh_repairs_}}},
          {"lnss_orbit_models", [&] {
             nlohmann::json m = nlohmann::json::object();
             for (const auto& o : scene_.lnss) m[o.name] = lnssModel(o);
             return m;
           }()},
          {"link", [&] {
             const link::ReceiverSettings& r = link_->receiver();
             nlohmann::json blocks = nlohmann::json::object();
             for (const gnss::GpsBlock b : gnss::kModelledGpsBlocks)
               blocks[std::string(gnss::toString(b))] = {{"tx_power_dbw", link_->transmitters().of(b).tx_power_dbw},
                                                          {"pattern", link_->transmitters().of(b).pattern->describe()}};
             return nlohmann::json{{"gps_blocks", blocks},
                                   {"receiver_pattern", link_->receivePattern().describe()},
                                   {"system_noise_temperature_k", r.system_noise_temperature_k},
                                   {"losses_db", r.losses_db},
                                   {"cn0_threshold_dbhz", r.cn0_threshold_dbhz},
                                   {"min_track_duration_s", r.min_track_duration_s}};
           }()},
          {"earth_orientation", {{"ut1_minus_utc_s", eop.ut1_minus_utc_s},
                                 {"xp_rad", eop.xp_rad}, {"yp_rad", eop.yp_rad}}}};
}

}  // namespace lnss
