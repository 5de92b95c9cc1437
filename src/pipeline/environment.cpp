#include "lnss/pipeline/environment.hpp"

#include "lnss/core/units.hpp"

#include <openssl/evp.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>

#include "lnss/core/error.hpp"
#include "lnss/core/read_file.hpp"
#include "lnss/gnss/almanac.hpp"
#include "lnss/gnss/rinex_nav.hpp"
#include "lnss/gnss/sp3.hpp"
#include "lnss/gnss/tle.hpp"
#include "lnss/gnss/tle_constellation.hpp"

#ifndef LNSS_VERSION
#define LNSS_VERSION "0.0.0"
#endif

namespace lnss::pipeline {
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

LoadedFile loadedFile(const std::string& role, const std::filesystem::path& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  return {role, path.string(), sha256File(path.string()), ec ? 0 : size};
}

nlohmann::json toJson(const std::vector<LoadedFile>& files) {
  nlohmann::json out = nlohmann::json::array();
  for (const LoadedFile& f : files)
    out.push_back({{"role", f.role}, {"path", f.path}, {"sha256", f.sha256}, {"size_bytes", f.size_bytes}});
  return out;
}

Environment::~Environment() = default;

void Environment::record(const std::string& role, const std::filesystem::path& path) {
  files_.push_back(loadedFile(role, path));
}

namespace {

// The files a factory read, for the provenance.
using Recorder = std::vector<LoadedFile>;

// ---- [constellation] -> an orbit provider and its satellites per system -------------------------
struct Constellation {
  std::unique_ptr<gnss::GpsOrbitProvider> orbits;  //!< GPS: filtered to the kept PRNs
  std::vector<gnss::GpsSatellite> satellites;      //!< in number order
  std::string model;
};
struct Constellations {
  Constellation gps;
  Constellation galileo;  //!< empty unless [constellation] systems lists Galileo
};

// GPS and, when the scene asks for them, the Galileo satellites of the same source (TLE + the
// catalogue's E rows, RINEX 3 'E' records, SP3 'E' satellites): each file is read once.
Constellations makeConstellations(const scene::SceneSettings& scene, Recorder& files) {
  const scene::ConstellationSettings& cs = scene.constellation;
  using Src = scene::ConstellationSettings::Source;
  const std::string file = cs.file.string();
  if (cs.galileo && (cs.source == Src::Yuma || cs.source == Src::Sem))
    throw InputError(scene.file.string(), 0, "constellation.systems", "Galileo only with a TLE, RINEX or SP3 source");
  files.push_back(loadedFile("constellation", cs.file));
  std::map<int, gnss::GpsSatellite> sats;
  std::string catalog_text;
  std::vector<gnss::CatalogEntry> catalog;
  if (!cs.satellite_catalog.empty()) {
    files.push_back(loadedFile("satellite_catalog", cs.satellite_catalog));
    catalog_text = readFileText(cs.satellite_catalog, "a readable satellite catalogue file");
    catalog = gnss::parseSatelliteCatalog(catalog_text, cs.satellite_catalog.string());
  }
  auto fromCatalog = [&](int prn, gnss::GpsSatellite& s) {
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
      gnss::GpsSatellite s{prn, 0, gnss::GpsBlock::Unknown, {}};
      fromCatalog(prn, s);
      sats[prn] = s;
    }
  };
  Constellations out;
  Constellation& c = out.gps;
  Constellation& g = out.galileo;
  // Galileo generations (IOV, FOC) and names come from the catalogue's E rows.
  std::vector<gnss::CatalogEntry> galileo_catalog;
  if (cs.galileo && !catalog_text.empty())
    galileo_catalog = gnss::parseSatelliteCatalog(catalog_text, cs.satellite_catalog.string(), gnss::GnssSystem::Galileo);
  auto galileoSatellite = [&](int n) {
    gnss::GpsSatellite s{n, 0, gnss::GpsBlock::Unknown, {}, gnss::GnssSystem::Galileo};
    for (const gnss::CatalogEntry& e : galileo_catalog)
      if (e.prn == n) {
        s.svn = e.svn;
        s.block = e.block;
        s.name = e.name;
      }
    if (s.block == gnss::GpsBlock::Unknown)
      throw InputError(cs.satellite_catalog.empty() ? file : cs.satellite_catalog.string(), 0, "constellation.satellite_catalog",
                       "an active catalogue row naming E" + std::string(n < 10 ? "0" : "") + std::to_string(n) +
                           "'s generation (IOV or FOC) for its transmit model",
                       "none found");
    return s;
  };
  auto adoptGalileo = [&](std::unique_ptr<gnss::GpsOrbitProvider> p, const std::string& model) {
    for (int n : p->prns()) g.satellites.push_back(galileoSatellite(n));
    g.orbits = std::move(p);
    g.model = model;
  };
  std::unique_ptr<gnss::GpsOrbitProvider> orbits;
  switch (cs.source) {
    case Src::Tle: {
      const std::vector<gnss::TleElements> tles = gnss::readTleFile(cs.file);
      auto tle = std::make_unique<gnss::TleConstellation>(tles, catalog, scene.earth_orientation);
      for (int prn : tle->prns()) {
        const gnss::CatalogEntry& e = tle->entry(prn);
        sats[prn] = {prn, e.svn, e.block, e.name};
      }
      orbits = std::move(tle);
      c.model = "TLE + SGP4/SDP4 (TEME -> ITRF via GMST82), propagated from each TLE epoch";
      if (cs.galileo) adoptGalileo(std::make_unique<gnss::TleConstellation>(tles, galileo_catalog, scene.earth_orientation), c.model);
      break;
    }
    case Src::Yuma:
    case Src::Sem: {
      gnss::AlmanacReadOptions opt;
      opt.week_reference = scene.scenario.start;
      opt.healthy_only = cs.healthy_only;
      auto recs = gnss::readAlmanac(file, cs.source == Src::Yuma ? gnss::AlmanacFormat::Yuma : gnss::AlmanacFormat::Sem, opt);
      for (const gnss::AlmanacRecord& r : recs) {
        gnss::GpsSatellite s{r.prn, r.svn, gnss::blockFromSemConfig(r.config_code), {}};
        fromCatalog(r.prn, s);
        sats[r.prn] = s;
      }
      orbits = std::make_unique<gnss::AlmanacConstellation>(std::move(recs));
      c.model = "GPS almanac, IS-GPS-200 Table 20-IV almanac orbit";
      break;
    }
    case Src::Rinex: {
      gnss::RinexNavFile nav = gnss::readRinexNav(file);
      gnss::BroadcastConstellationOptions opt;
      opt.healthy_only = cs.healthy_only;
      auto bc = std::make_unique<gnss::BroadcastConstellation>(std::move(nav.ephemerides), opt);
      adoptPrns(*bc);
      orbits = std::move(bc);
      c.model = "RINEX broadcast ephemeris, IS-GPS-200 Table 20-IV";
      if (cs.galileo)
        adoptGalileo(std::make_unique<gnss::BroadcastConstellation>(std::move(nav.galileo), opt),
                     "RINEX broadcast ephemeris, Galileo OS SIS ICD 5.1.1");
      break;
    }
    case Src::Sp3: {
      const gnss::Sp3File sp3_file = gnss::readSp3(file);
      auto sp3 = std::make_unique<gnss::Sp3Table>(sp3_file);
      adoptPrns(*sp3);
      orbits = std::move(sp3);
      c.model = "SP3 precise orbit, Lagrange interpolation";
      if (cs.galileo) adoptGalileo(std::make_unique<gnss::Sp3Table>(sp3_file, gnss::Sp3TableOptions{.system = 'E'}), c.model);
      break;
    }
  }
  std::vector<int> keep;
  for (const auto& [prn, s] : sats) {
    if (std::find(cs.exclude_prns.begin(), cs.exclude_prns.end(), prn) != cs.exclude_prns.end()) continue;
    keep.push_back(prn);
    c.satellites.push_back(s);
  }
  if (cs.expected_count && static_cast<int>(c.satellites.size()) != *cs.expected_count) {
    throw InputError(scene.file.string(), 0, "constellation.expected_count",
                     std::to_string(*cs.expected_count) + " GPS satellites",
                     "the constellation file gives " + std::to_string(c.satellites.size()));
  }
  if (cs.galileo && g.satellites.empty())
    throw InputError(file, 0, "constellation.systems", "Galileo satellites in the constellation file", "it has none");
  c.orbits = std::make_unique<FilteredOrbits>(std::move(orbits), std::move(keep));
  return out;
}

// ---- [propagation] -> the force-model settings and the (truncated) lunar gravity field ---------
orbit::ForceModelSettings forceModelSettings(const scene::PropagationChoice& p) {
  orbit::ForceModelSettings fs;
  fs.gravity_file = p.gravity_file;
  if (p.gravity_degree) fs.degree = *p.gravity_degree;
  fs.order = p.gravity_order.value_or(fs.degree);
  fs.earth = p.earth_third_body;
  fs.sun = p.sun_third_body;
  fs.srp = p.solar_radiation_pressure;
  fs.srp_area_m2 = p.srp_area_m2;
  fs.mass_kg = p.mass_kg;
  fs.cr = p.reflectivity_cr;
  fs.validate();
  return fs;
}

orbit::GravityField makeGravity(const orbit::ForceModelSettings& fs, const std::string& scene_file, Recorder& files) {
  orbit::GravityField field = fs.gravity_file.empty() ? orbit::defaultLunarGravity() : orbit::readGravityFile(fs.gravity_file);
  if (!fs.gravity_file.empty()) files.push_back(loadedFile("gravity_field", fs.gravity_file));
  if (fs.degree > field.degree || fs.order > field.order) {
    throw InputError(scene_file, 0, "propagation.gravity_degree",
                     "a degree/order the field has (" + std::to_string(field.degree) + "x" + std::to_string(field.order) + ")",
                     "got " + std::to_string(fs.degree) + "x" + std::to_string(fs.order));
  }
  return field.truncated(fs.degree, fs.order);
}

// ---- [gps_antennas] + [receiver] -> the link budget -------------------------------------------
// One system's transmitters: the built-in (or the scene's) block model, per-block pattern
// files, the power offset.
link::GpsTransmitters makeTransmitters(const scene::GpsAntennaChoice& ga, const char* what, link::GpsTransmitters builtin,
                                       Recorder& files) {
  link::GpsTransmitters tx;
  if (ga.model_file.empty()) {
    tx = std::move(builtin);
  } else {
    files.push_back(loadedFile(std::string(what) + "_antenna_model", ga.model_file));
    tx = link::readGpsTransmitters(ga.model_file);
  }
  for (const auto& [block, o] : ga.overrides) {
    files.push_back(loadedFile(std::string(what) + "_antenna_pattern:" + std::string(gnss::toString(block)), o.pattern_file));
    const int idx = link::GpsTransmitters::blockIndex(block);
    tx.blocks[idx].pattern = link::readPatternFile(o.pattern_file, o.offset_db);
    tx.sources[idx] = o.pattern_file.string();
  }
  for (link::Transmitter& t : tx.blocks)
    if (t.pattern) t.tx_power_dbw += ga.tx_power_offset_db;
  return tx;
}

std::unique_ptr<link::LinkBudget> makeLinkBudget(const scene::SceneSettings& scene, Recorder& files) {
  link::GpsTransmitters tx = makeTransmitters(scene.gps_antennas, "gps", link::defaultGpsTransmitters(), files);
  if (scene.constellation.galileo) {
    const link::GpsTransmitters gal =
        makeTransmitters(scene.galileo_antennas, "galileo", link::defaultGalileoTransmitters(), files);
    for (const gnss::GpsBlock b : gnss::kModelledGalileoBlocks)
      if (!gal.has(b))
        throw InputError(scene.galileo_antennas.model_file.string(), 0, "block", "a Galileo transmit model for " + std::string(gnss::toString(b)),
                         "missing");
    tx.adopt(gal, scene.galileo_antennas.model_file.empty() ? "built-in galileo_e1_blocks.toml" : scene.galileo_antennas.model_file.string());
  }
  const link::ReceiverSettings& rs = scene.receiver;
  std::shared_ptr<const link::AntennaPattern> rx;
  if (!rs.pattern_file.empty()) {
    files.push_back(loadedFile("receiver_pattern", rs.pattern_file));
    rx = link::readPatternFile(rs.pattern_file);
  } else {
    rx = std::make_shared<link::ParabolicBeamPattern>(rs.boresight_gain_dbi, rs.beamwidth_3db_deg * units::kDegree,
                                                      rs.sidelobe_floor_dbi, scene.file.string() + " [receiver]");
  }
  return std::make_unique<link::LinkBudget>(std::move(tx), std::move(rx), rs);
}

}  // namespace

Environment::Environment(const scene::SceneSettings& scene) : scene_(scene) {
  scene_.validate();
  if (!scene_.file.empty() && std::filesystem::is_regular_file(scene_.file)) record("scene", scene_.file);
  // Ephemeris and frames.
  EphemerisSettings es;
  es.backend = scene_.ephemeris.backend == scene::EphemerisChoice::Backend::SwissEph ? EphemerisSettings::Backend::SwissEph
                                                                                       : EphemerisSettings::Backend::Erfa;
  es.swiss_ephemeris_dir = scene_.ephemeris.swiss_ephemeris_dir.string();
  ephemeris_ = makeEphemeris(es);
  if (es.backend == EphemerisSettings::Backend::SwissEph)
    for (const char* f : {"semo_18.se1", "sepl_18.se1"}) record("ephemeris", scene_.ephemeris.swiss_ephemeris_dir / f);
  body_states_ = std::make_unique<EphemerisBodyStates>(*ephemeris_);
  frames_ = std::make_unique<FrameService>(*body_states_, scene_.earth_orientation);
  // Every input file is read (and so checked) here, before any long computation.
  Constellations c = makeConstellations(scene_, files_);
  gps_orbits_ = std::move(c.gps.orbits);
  gps_ = std::move(c.gps.satellites);
  constellation_model_ = std::move(c.gps.model);
  galileo_orbits_ = std::move(c.galileo.orbits);
  galileo_ = std::move(c.galileo.satellites);
  const orbit::ForceModelSettings fs = forceModelSettings(scene_.propagation);
  gravity_ = makeGravity(fs, scene_.file.string(), files_);
  link_ = makeLinkBudget(scene_, files_);
  // The LNSS orbits (an OEM file is read here).
  const orbit::PropagatorSettings ps = propagatorSettings(scene_.propagation);
  dynamics_ = std::make_unique<const OrbitDynamics>(OrbitDynamics{
      *ephemeris_, *frames_, gravity_, fs, ps, scene_.propagation.model == scene::PropagationChoice::Model::TwoBody,
      scene_.file.string()});
  for (const scene::LnssSatellite& o : scene_.lnss) {
    if (const auto* oem = std::get_if<scene::OemOrbit>(&o.orbit)) record("oem:" + o.name, oem->file);
    orbits_.push_back(makeLnssOrbit(o, *dynamics_));
  }
}

const LnssOrbit& Environment::lnss(std::string_view name) const {
  for (const auto& o : orbits_)
    if (o->name() == name) return *o;
  std::string known;
  for (const auto& o : orbits_) known += (known.empty() ? "" : ", ") + o->name();
  throw InputError(scene_.file.string(), 0, "satellite", "an LNSS satellite of the scene: " + known,
                   "got '" + std::string(name) + "'");
}

StateVector computeState(const Environment& env, std::string_view name, const Epoch& t, FrameId frame) {
  if (name.size() == 3 && std::isdigit(static_cast<unsigned char>(name[1])) && std::isdigit(static_cast<unsigned char>(name[2]))) {
    const int n = (name[1] - '0') * 10 + (name[2] - '0');
    const char letter = static_cast<char>(std::toupper(static_cast<unsigned char>(name[0])));
    if (letter == 'G')
      for (const gnss::GpsSatellite& s : env.gps())
        if (s.prn == n) return env.frames().convert(StateVector{t, FrameId::ITRF, env.gpsOrbits().stateEcef(n, t)}, frame);
    if (letter == 'E' && env.galileoOrbits())
      for (const gnss::GpsSatellite& s : env.galileo())
        if (s.prn == n)
          return env.frames().convert(StateVector{t, FrameId::ITRF, env.galileoOrbits()->stateEcef(n, t)}, frame);
  }
  const scene::SceneSettings& sc = env.scene();
  const scene::LnssSatellite* sat = nullptr;
  try {
    sat = &sc.resolveLnss(name);
  } catch (const InputError&) {
    std::string known;
    for (const auto& o : sc.lnss) known += (known.empty() ? "" : ", ") + o.name;
    for (const gnss::GpsSatellite& s : env.gps()) known += (known.empty() ? "" : ", ") + s.id();
    for (const gnss::GpsSatellite& s : env.galileo()) known += ", " + s.id();
    throw InputError(sc.file.string(), 0, "satellite", "a satellite of the scene: " + known, "got '" + std::string(name) + "'");
  }
  const PosVel mci = env.lnss(sat->name).propagateTo(t);
  return env.frames().convert(StateVector{t, FrameId::MoonInertial, mci}, frame);
}

nlohmann::json Environment::provenance() const {
  const EopSettings& eop = scene_.earth_orientation;
  return {{"lnss_version", LNSS_VERSION},
          {"scene", scene_.file.string()},
          {"files", toJson(files_)},
          {"ephemeris", std::string(ephemeris_->name())},
          {"constellation", constellation_model_},
          {"lnss_orbit_models", [&] {
             nlohmann::json m = nlohmann::json::object();
             for (const auto& o : orbits_) m[o->name()] = o->model();
             return m;
           }()},
          {"link", [&] {
             const link::ReceiverSettings& r = link_->receiver();
             nlohmann::json blocks = nlohmann::json::object();
             for (const gnss::GpsBlock b : gnss::kModelledGpsBlocks)
               blocks[std::string(gnss::toString(b))] = {{"tx_power_dbw", link_->transmitters().of(b).tx_power_dbw},
                                                          {"pattern", link_->transmitters().of(b).pattern->describe()}};
             nlohmann::json j{{"gps_blocks", blocks},
                              {"receiver_pattern", link_->receivePattern().describe()},
                              {"system_noise_temperature_k", r.system_noise_temperature_k},
                              {"losses_db", r.losses_db},
                              {"cn0_threshold_dbhz", r.cn0_threshold_dbhz},
                              {"min_track_duration_s", r.min_track_duration_s}};
             if (!galileo_.empty()) {
               nlohmann::json gal = nlohmann::json::object();
               for (const gnss::GpsBlock b : gnss::kModelledGalileoBlocks)
                 gal[std::string(gnss::toString(b))] = {{"tx_power_dbw", link_->transmitters().of(b).tx_power_dbw},
                                                        {"pattern", link_->transmitters().of(b).pattern->describe()}};
               j["galileo_blocks"] = gal;
               j["galileo_cn0_threshold_dbhz"] = r.thresholdFor(gnss::GnssSystem::Galileo);
             }
             return j;
           }()},
          {"earth_orientation", {{"ut1_minus_utc_s", eop.ut1_minus_utc_s},
                                 {"xp_rad", eop.xp_rad}, {"yp_rad", eop.yp_rad}}}};
}

PosVel bodyStateIn(const Ephemeris& eph, const FrameService& frames, Body target, Body center, const Epoch& t,
                   FrameId frame) {
  const FrameId icrf_axes = center == Body::Moon ? FrameId::MoonInertial : FrameId::GCRF;
  return frames.convert(eph.state(target, center, t), icrf_axes, frame, t);
}

FrameId outputFrameAbout(const std::string& name, Body center, const std::string& option) {
  FrameId f;
  try {
    f = frameIdFromString(name);
  } catch (const InputError&) {
    throw UsageError(option + ": expected ICRF, ITRF, TEME (Earth-centred) or MoonME, MoonPA, "
                     "EarthMoonRotating (Moon-centred), got '" + name + "'");
  }
  const bool moon = center == Body::Moon;
  if (f == FrameId::ICRF || f == FrameId::GCRF || f == FrameId::MoonInertial)
    return moon ? FrameId::MoonInertial : FrameId::GCRF;
  const bool moon_frame = f == FrameId::MoonME || f == FrameId::MoonPA || f == FrameId::EarthMoonRotating;
  if (moon != moon_frame) {
    throw UsageError(option + " " + name + " is " + (moon_frame ? "Moon" : "Earth") +
                     "-centred; it does not fit --center " + (moon ? "moon" : "earth"));
  }
  return f;
}

StandaloneBodyState bodyStateWithoutScene(EphemerisSettings::Backend backend, Body target, Body center,
                                          const Epoch& t, FrameId frame) {
  EphemerisSettings es;
  es.backend = backend;
  const auto eph = makeEphemeris(es);
  const EphemerisBodyStates bodies(*eph);
  const FrameService frames(bodies);
  return {bodyStateIn(*eph, frames, target, center, t, frame), std::string(eph->name())};
}

}  // namespace lnss::pipeline
