#include "lnss/scene/scene.hpp"
#include "lnss/core/read_file.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <set>
#include <span>
#include <sstream>

#include "lnss/core/constants.hpp"
#include "lnss/core/error.hpp"
#include "lnss/core/units.hpp"
#include "lnss/ephem/ephemeris.hpp"

namespace lnss::scene {
namespace {

namespace fs = std::filesystem;

// Reads one TOML table against the schema: typed getters mark keys as used, and finish()
// reports every key nobody asked for. Problems are collected, not thrown one by one, so a
// user sees all of them at once.
class TableReader {
 public:
  TableReader(const toml::table& table, std::string path, const std::string& file,
              std::vector<InputError>& problems)
      : table_(table), path_(std::move(path)), file_(file), problems_(problems) {}

  std::string field(std::string_view key) const {
    return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  }
  std::size_t lineOf(const toml::node* node) const {
    if (node) return node->source().begin.line;
    return table_.source().begin.line;
  }
  void problem(std::string_view key, const toml::node* node, const std::string& expected,
               const std::string& detail = {}) {
    problems_.emplace_back(file_, lineOf(node), field(key), expected, detail);
  }

  const toml::node* get(std::string_view key) {
    used_.insert(std::string(key));
    return table_.get(key);
  }
  bool has(std::string_view key) const { return table_.contains(key); }

  std::optional<std::string> optString(std::string_view key) {
    const toml::node* n = get(key);
    if (!n) return std::nullopt;
    if (auto v = n->value<std::string>()) return *v;
    problem(key, n, "a string", "got a " + typeName(*n));
    return std::nullopt;
  }
  std::string requireString(std::string_view key, const std::string& expected) {
    if (!has(key)) {
      problem(key, nullptr, expected, "the key is missing");
      used_.insert(std::string(key));
      return {};
    }
    return optString(key).value_or(std::string());
  }

  std::optional<double> optNumber(std::string_view key, double min, double max,
                                  const std::string& expected) {
    const toml::node* n = get(key);
    if (!n) return std::nullopt;
    if (!n->is_number()) {
      problem(key, n, expected, "got a " + typeName(*n));
      return std::nullopt;
    }
    const double v = n->value<double>().value_or(NAN);
    if (!(v >= min && v <= max)) {
      std::ostringstream os;
      os << "got " << v;
      problem(key, n, expected, os.str());
      return std::nullopt;
    }
    return v;
  }
  double requireNumber(std::string_view key, double min, double max, const std::string& expected) {
    if (!has(key)) {
      problem(key, nullptr, expected, "the key is missing");
      used_.insert(std::string(key));
      return 0.0;
    }
    return optNumber(key, min, max, expected).value_or(0.0);
  }

  std::optional<bool> optBool(std::string_view key) {
    const toml::node* n = get(key);
    if (!n) return std::nullopt;
    if (auto v = n->value_exact<bool>()) return *v;
    problem(key, n, "true or false", "got a " + typeName(*n));
    return std::nullopt;
  }

  std::optional<Epoch> optEpoch(std::string_view key) {
    const toml::node* n = get(key);
    if (!n) return std::nullopt;
    const auto s = n->value<std::string>();
    if (!s) {
      problem(key, n, "an ISO 8601 epoch string such as \"2025-11-09T00:00:00 UTC\"",
              "got a " + typeName(*n));
      return std::nullopt;
    }
    try {
      return Epoch::parse(*s, TimeScale::UTC);
    } catch (const InputError& e) {
      problem(key, n, e.expected() + " (" + e.field() + ")", "got \"" + *s + "\"");
      return std::nullopt;
    }
  }
  Epoch requireEpoch(std::string_view key) {
    if (!has(key)) {
      problem(key, nullptr, "an ISO 8601 epoch string", "the key is missing");
      used_.insert(std::string(key));
      return {};
    }
    return optEpoch(key).value_or(Epoch());
  }

  //! A numeric array of exactly n entries.
  std::optional<Eigen::Vector3d> optVector3(std::string_view key, const std::string& expected) {
    const toml::node* n = get(key);
    if (!n) return std::nullopt;
    const toml::array* a = n->as_array();
    if (!a || a->size() != 3) {
      problem(key, n, expected, "got " + (a ? std::to_string(a->size()) + " entries" : "a " + typeName(*n)));
      return std::nullopt;
    }
    Eigen::Vector3d v;
    for (std::size_t i = 0; i < 3; ++i) {
      const auto x = (*a)[i].value<double>();
      if (!x || !std::isfinite(*x) || !(*a)[i].is_number()) {
        problem(key, &(*a)[i], expected, "entry " + std::to_string(i) + " is not a finite number");
        return std::nullopt;
      }
      v[static_cast<Eigen::Index>(i)] = *x;
    }
    return v;
  }

  std::vector<int> optIntArray(std::string_view key, int min, int max, const std::string& expected) {
    std::vector<int> out;
    const toml::node* n = get(key);
    if (!n) return out;
    const toml::array* a = n->as_array();
    if (!a) {
      problem(key, n, expected, "got a " + typeName(*n));
      return out;
    }
    for (const toml::node& e : *a) {
      const auto v = e.value_exact<int64_t>();
      if (!v || *v < min || *v > max) {
        problem(key, &e, expected, "an entry is out of range or not an integer");
        continue;
      }
      out.push_back(static_cast<int>(*v));
    }
    return out;
  }

  const toml::table* optTable(std::string_view key) {
    const toml::node* n = get(key);
    if (!n) return nullptr;
    if (const toml::table* t = n->as_table()) return t;
    problem(key, n, "a table [" + field(key) + "]", "got a " + typeName(*n));
    return nullptr;
  }

  std::optional<fs::path> optPath(std::string_view key, const fs::path& base,
                                  const std::vector<fs::path>& data_dirs,
                                  const std::string& expected = "an existing file") {
    const toml::node* n = get(key);
    const auto s = optStringNoMark(n, key);
    if (!s) return std::nullopt;
    return resolvePath(key, n, *s, base, data_dirs, expected);
  }

  //! A path or an array of paths (each resolved as optPath does).
  std::vector<fs::path> optPathList(std::string_view key, const fs::path& base,
                                    const std::vector<fs::path>& data_dirs,
                                    const std::string& expected = "an existing file") {
    const toml::node* n = get(key);
    std::vector<fs::path> out;
    if (!n) return out;
    if (n->is_string()) {
      if (auto p = optPath(key, base, data_dirs, expected)) out.push_back(*p);
      return out;
    }
    const toml::array* a = n->as_array();
    if (!a || a->empty()) {
      problem(key, n, expected + " (a path or a non-empty array of paths)", a ? "got an empty array" : "got a " + typeName(*n));
      return out;
    }
    for (const toml::node& e : *a) {
      const auto v = e.value_exact<std::string>();
      if (!v) {
        problem(key, &e, expected, "an entry is not a string");
        continue;
      }
      if (auto p = resolvePath(key, &e, *v, base, data_dirs, expected)) out.push_back(*p);
    }
    return out;
  }

  std::optional<fs::path> resolvePath(std::string_view key, const toml::node* n, const std::string& s, const fs::path& base,
                                      const std::vector<fs::path>& data_dirs, const std::string& expected) {
    const fs::path p(s);
    std::vector<fs::path> tried;
    if (p.is_absolute()) {
      tried.push_back(p);
    } else {
      tried.push_back(base / p);
      for (const fs::path& d : data_dirs) tried.push_back(d / p);
    }
    for (const fs::path& t : tried) {
      std::error_code ec;
      if (fs::is_regular_file(t, ec) || fs::is_directory(t, ec)) return fs::weakly_canonical(t);
    }
    std::string list;
    for (const fs::path& t : tried) list += (list.empty() ? "" : ", ") + t.string();
    problem(key, n, expected, "tried " + list);
    return std::nullopt;
  }

  void finish() {
    for (auto&& [k, v] : table_) {
      if (!used_.count(std::string(k.str()))) {
        problems_.emplace_back(file_, v.source().begin.line, field(k.str()), "a known key",
                               "'" + std::string(k.str()) + "' is not in the scene schema");
      }
    }
  }

  static std::string typeName(const toml::node& n) {
    switch (n.type()) {
      case toml::node_type::string: return "string";
      case toml::node_type::integer: return "integer";
      case toml::node_type::floating_point: return "float";
      case toml::node_type::boolean: return "boolean";
      case toml::node_type::table: return "table";
      case toml::node_type::array: return "array";
      default: return "date/time (write epochs as quoted strings)";
    }
  }

 private:
  std::optional<std::string> optStringNoMark(const toml::node* n, std::string_view key) {
    if (!n) return std::nullopt;
    if (auto v = n->value<std::string>()) return *v;
    problem(key, n, "a path string", "got a " + typeName(*n));
    return std::nullopt;
  }

  const toml::table& table_;
  std::string path_;
  const std::string& file_;
  std::vector<InputError>& problems_;
  std::set<std::string> used_;
};

// Each table of the array of tables `key` in `top`, with its label "key[i]"; anything else under
// `key` is a problem naming it (`expected`). Nothing when the key is absent.
template <class F>
void forEachTable(TableReader& top, const char* key, const std::string& expected, F&& f) {
  const toml::node* n = top.get(key);
  if (!n) return;
  const toml::array* arr = n->as_array();
  if (!arr || !arr->is_array_of_tables()) {
    top.problem(key, n, expected);
    return;
  }
  std::size_t i = 0;
  for (const toml::node& e : *arr) f(*e.as_table(), std::string(key) + "[" + std::to_string(i++) + "]");
}

FrameId parseFrame(TableReader& r, std::string_view key, FrameId fallback,
                   std::initializer_list<FrameId> allowed) {
  const auto s = r.optString(key);
  if (!s) return fallback;
  std::string names;
  for (FrameId f : allowed) {
    names += (names.empty() ? "" : ", ") + std::string(toString(f));
    if (*s == toString(f)) return f;
  }
  r.problem(key, r.get(key), "one of " + names, "got \"" + *s + "\"");
  return fallback;
}

void readLnss(TableReader& r, const ScenarioSettings& scenario, LnssSatellite& sat,
              const fs::path& base_dir, const std::vector<fs::path>& data_dirs) {
  sat.name = r.requireString("name", "a satellite name such as \"ELFO\"");
  const std::string kind = r.requireString("orbit", "\"keplerian\", \"cartesian\", \"nrho\" or \"oem\"");
  if (const auto c = r.optString("center"); c && *c != "moon") {
    r.problem("center", r.get("center"), "\"moon\" (LNSS orbits are Moon-centred)", "got \"" + *c + "\"");
  }
  const Epoch epoch = r.optEpoch("epoch").value_or(scenario.start);
  // The state of a cartesian orbit, and the phase of an NRHO.
  auto readCartesian = [&]() {
    CartesianOrbit c;
    c.epoch = epoch;
    if (!r.has("epoch")) r.problem("epoch", nullptr, "the epoch of the cartesian state", "the key is missing");
    c.frame = parseFrame(r, "frame", FrameId::EarthMoonRotating,
                         {FrameId::EarthMoonRotating, FrameId::MoonInertial, FrameId::MoonME, FrameId::MoonPA});
    if (auto p = r.optVector3("position_km", "3 finite numbers [x, y, z] in km")) c.position_m = *p * units::kKilometre;
    else if (!r.has("position_km")) r.problem("position_km", nullptr, "[x, y, z] in km", "the key is missing");
    if (auto v = r.optVector3("velocity_kmps", "3 finite numbers [vx, vy, vz] in km/s")) c.velocity_mps = *v * units::kKilometre;
    else if (!r.has("velocity_kmps")) r.problem("velocity_kmps", nullptr, "[vx, vy, vz] in km/s", "the key is missing");
    if (c.position_m.norm() > 0 && c.position_m.norm() < constants::kMoonMeanRadius_m) {
      r.problem("position_km", r.get("position_km"), "a position outside the Moon (|r| > 1737.4 km)");
    }
    return c;
  };
  if (kind == "keplerian") {
    KeplerianOrbit o;
    o.epoch = epoch;
    o.frame = parseFrame(r, "frame", FrameId::MoonME,
                         {FrameId::MoonME, FrameId::MoonPA, FrameId::MoonInertial});
    const bool has_a = r.has("semi_major_axis_km"), has_alt = r.has("altitude_km");
    if (has_a == has_alt) {
      r.problem("semi_major_axis_km", nullptr, "exactly one of semi_major_axis_km or altitude_km");
      r.get("semi_major_axis_km");
      r.get("altitude_km");
    } else if (has_a) {
      o.semi_major_axis_m = r.requireNumber("semi_major_axis_km", 1737.4, 1e6, "a semi-major axis in km above the lunar radius (1737.4 km)") * units::kKilometre;
    } else {
      o.semi_major_axis_m = constants::kMoonMeanRadius_m + r.requireNumber("altitude_km", 0.0, 1e6, "an altitude >= 0 km") * units::kKilometre;
    }
    o.eccentricity = r.requireNumber("eccentricity", 0.0, 0.999999, "an eccentricity in [0, 1) (an ellipse)");
    o.inclination_rad = r.requireNumber("inclination_deg", 0.0, 180.0, "an inclination in [0, 180] deg") * units::kDegree;
    o.raan_rad = r.requireNumber("raan_deg", -360.0, 360.0, "a RAAN in [-360, 360] deg") * units::kDegree;
    o.arg_periapsis_rad = r.requireNumber("arg_periapsis_deg", -360.0, 360.0, "an argument of periapsis in [-360, 360] deg") * units::kDegree;
    o.mean_anomaly_rad = r.requireNumber("mean_anomaly_deg", -360.0, 360.0, "a mean anomaly in [-360, 360] deg") * units::kDegree;
    if (o.semi_major_axis_m > 0 && o.semi_major_axis_m * (1.0 - o.eccentricity) < constants::kMoonMeanRadius_m) {
      r.problem("eccentricity", r.get("eccentricity"),
                "a periapsis radius a(1-e) above the lunar mean radius 1737.4 km",
                "got " + std::to_string(o.semi_major_axis_m * (1.0 - o.eccentricity) / 1e3) + " km");
    }
    sat.orbit = o;
  } else if (kind == "cartesian") {
    sat.orbit = readCartesian();
  } else if (kind == "nrho") {
    NrhoOrbit o;
    o.perilune_radius_m = r.optNumber("perilune_radius_km", 1800.0, 20000.0,
                                      "a perilune radius in km, 1800 (above the Moon) .. 20000")
                              .value_or(4500.0) * units::kKilometre;
    o.hold_period_band = r.optBool("hold_period_band").value_or(false);
    o.phase = readCartesian();
    sat.orbit = o;
  } else if (kind == "oem") {
    OemOrbit o;
    if (!r.has("file")) r.problem("file", nullptr, "the CCSDS OEM file", "the key is missing");
    if (auto f = r.optPath("file", base_dir, data_dirs)) o.file = *f;
    o.object_name = r.optString("object_name").value_or("");
    sat.orbit = o;
  } else if (!kind.empty()) {
    r.problem("orbit", r.get("orbit"), "\"keplerian\", \"cartesian\", \"nrho\" or \"oem\"", "got \"" + kind + "\"");
  }
  r.finish();
}

}  // namespace

const LnssSatellite* SceneSettings::findLnss(std::string_view name) const {
  for (const LnssSatellite& o : lnss)
    if (o.name == name) return &o;
  return nullptr;
}

const LnssSatellite& SceneSettings::resolveLnss(std::string_view name, const std::string& field) const {
  const auto same = [](std::string_view a, std::string_view b) {
    return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
             return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
           });
  };
  if (const LnssSatellite* exact = findLnss(name)) return *exact;
  const LnssSatellite* found = nullptr;
  int matches = 0;
  for (const LnssSatellite& o : lnss)
    if (same(o.name, name)) found = &o, ++matches;
  if (matches == 1) return *found;
  if (matches == 0 && same(name, "LNSS") && lnss.size() == 1) return lnss.front();
  std::string known;
  for (const LnssSatellite& o : lnss) known += (known.empty() ? "" : ", ") + o.name;
  throw InputError(file.string(), 0, field,
                   lnss.empty() ? std::string("a scene with an [[lnss]] satellite")
                                : "an LNSS satellite of the scene: " + known + (lnss.size() == 1 ? " (or LNSS)" : ""),
                   matches > 1 ? "'" + std::string(name) + "' matches several names (they differ only in case)"
                               : "got '" + std::string(name) + "'");
}

void SceneSettings::validate() const {
  std::vector<InputError> problems;
  const std::string f = file.string();
  if (schema_version != 1) problems.emplace_back(f, 0, "schema_version", "1");
  if (scenario.duration <= Duration()) problems.emplace_back(f, 0, "scenario.duration_days", "> 0");
  if (scenario.step <= Duration()) problems.emplace_back(f, 0, "scenario.step_s", "> 0");
  if (scenario.step > scenario.duration && scenario.duration > Duration())
    problems.emplace_back(f, 0, "scenario.step_s", "a step no longer than the duration");
  try {
    receiver.validate(f + " [receiver]");
  } catch (const InputError& e) {
    problems.push_back(e);
  }
  std::set<std::string> names;
  for (const LnssSatellite& o : lnss) {
    if (!names.insert(o.name).second)
      problems.emplace_back(f, 0, "lnss.name", "unique satellite names", "'" + o.name + "' repeats");
    if (o.name.size() == 3 && (o.name[0] == 'G' || o.name[0] == 'E') && std::isdigit(static_cast<unsigned char>(o.name[1])))
      problems.emplace_back(f, 0, "lnss.name", "a name that is not a GNSS satellite's (Gnn, Enn)", "got '" + o.name + "'");
  }
  try {
    earth_orientation.validate();
  } catch (const InputError& e) {
    problems.push_back(e);
  }
  if (!problems.empty()) throw InputError::combine(problems);
}

SceneSettings parseScene(std::string_view toml_text, const std::string& name,
                         const fs::path& base_dir, const std::vector<fs::path>& data_dirs) {
  toml::table root;
  try {
    root = toml::parse(toml_text, name);
  } catch (const toml::parse_error& e) {
    throw InputError(name, e.source().begin.line, "", "valid TOML", std::string(e.description()));
  }
  std::vector<InputError> problems;
  SceneSettings s;
  s.file = name;
  TableReader top(root, "", name, problems);
  s.schema_version = static_cast<int>(top.requireNumber("schema_version", 1, 1, "schema_version = 1"));

  if (const toml::table* t = top.optTable("scenario")) {
    TableReader r(*t, "scenario", name, problems);
    s.scenario.name = r.requireString("name", "a scenario name");
    s.scenario.start = r.requireEpoch("start");
    s.scenario.duration = Duration::days(r.requireNumber("duration_days", 1e-6, 36600.0, "a duration in days, 0 < d <= 36600"));
    s.scenario.step = Duration::seconds(r.requireNumber("step_s", 1e-3, 86400.0, "a step in seconds, 0.001 <= step <= 86400"));
    r.finish();
  } else {
    top.problem("scenario", nullptr, "a [scenario] table", "it is missing");
  }

  // Default "swisseph" (issue 14): JPL DE431 through the Swiss Ephemeris files of Debian's
  // swe-basic-data, metre-level; ERFA's Moon98 is 15 km off DE431 (tests/data/ephem/README.md).
  if (const toml::table* t = top.optTable("ephemeris")) {
    TableReader r(*t, "ephemeris", name, problems);
    const std::string b = r.optString("backend").value_or("swisseph");
    if (b == "erfa") s.ephemeris.backend = EphemerisChoice::Backend::Erfa;
    else if (b == "swisseph") s.ephemeris.backend = EphemerisChoice::Backend::SwissEph;
    else r.problem("backend", r.get("backend"), "\"erfa\" or \"swisseph\"", "got \"" + b + "\"");
    const bool swiss = s.ephemeris.backend == EphemerisChoice::Backend::SwissEph;
    bool dir_ok = true;
    if (r.has("swiss_ephemeris_dir")) {
      const auto p = r.optPath("swiss_ephemeris_dir", base_dir, data_dirs,
                               swiss ? std::string(kSwissEphemerisFilesExpected) : "an existing folder");
      if (p) s.ephemeris.swiss_ephemeris_dir = *p;
      dir_ok = p.has_value();
    }
    if (swiss && dir_ok) {
      if (auto why = swissEphemerisDirectoryProblem(s.ephemeris.swiss_ephemeris_dir.string())) {
        if (r.has("swiss_ephemeris_dir")) r.problem("swiss_ephemeris_dir", r.get("swiss_ephemeris_dir"), kSwissEphemerisFilesExpected, *why);
        else r.problem("backend", r.get("backend"), kSwissEphemerisFilesExpected,
                       *why + (r.has("backend") ? "" : " (\"swisseph\" is the default backend)"));
      }
    }
    r.finish();
  } else if (auto why = swissEphemerisDirectoryProblem(s.ephemeris.swiss_ephemeris_dir.string())) {
    top.problem("ephemeris.backend", nullptr, kSwissEphemerisFilesExpected,
                *why + " (no [ephemeris] table: \"swisseph\" is the default backend)");
  }

  if (const toml::table* t = top.optTable("earth_orientation")) {
    TableReader r(*t, "earth_orientation", name, problems);
    s.earth_orientation.ut1_minus_utc_s = r.optNumber("ut1_minus_utc_s", -0.9, 0.9, "|dUT1| <= 0.9 s").value_or(0.0);
    s.earth_orientation.xp_rad = r.optNumber("xp_arcsec", -1.0, 1.0, "|xp| <= 1 arcsec").value_or(0.0) * units::kArcsecond;
    s.earth_orientation.yp_rad = r.optNumber("yp_arcsec", -1.0, 1.0, "|yp| <= 1 arcsec").value_or(0.0) * units::kArcsecond;
    r.finish();
  }

  if (const toml::table* t = top.optTable("constellation")) {
    TableReader r(*t, "constellation", name, problems);
    using Src = ConstellationSettings::Source;
    const std::string src = r.requireString("source", "\"tle\", \"yuma\", \"sem\", \"sp3\" or \"rinex\"");
    if (src == "tle") s.constellation.source = Src::Tle;
    else if (src == "yuma") s.constellation.source = Src::Yuma;
    else if (src == "sem") s.constellation.source = Src::Sem;
    else if (src == "sp3") s.constellation.source = Src::Sp3;
    else if (src == "rinex") s.constellation.source = Src::Rinex;
    else if (!src.empty()) r.problem("source", r.get("source"), "\"tle\", \"yuma\", \"sem\", \"sp3\" or \"rinex\"", "got \"" + src + "\"");
    if (!r.has("file")) r.problem("file", nullptr, "the constellation file", "the key is missing");
    if (auto p = r.optPath("file", base_dir, data_dirs)) s.constellation.file = *p;
    if (r.has("satellite_catalog")) {
      if (auto p = r.optPath("satellite_catalog", base_dir, data_dirs)) s.constellation.satellite_catalog = *p;
    } else if (s.constellation.source == Src::Tle) {
      r.problem("satellite_catalog", nullptr, "a PRN/SVN/block table for TLE constellations (e.g. /usr/share/rtklib/TLE_GNSS_SATNO.txt)", "the key is missing");
    }
    s.constellation.healthy_only = r.optBool("healthy_only").value_or(true);
    s.constellation.exclude_prns = r.optIntArray("exclude_prns", 1, 32, "PRN numbers 1..32");
    if (auto n = r.optNumber("expected_count", 1, 32, "a satellite count 1..32")) s.constellation.expected_count = static_cast<int>(*n);
    if (const toml::node* n = r.get("systems")) {
      const std::string expected = "an array of system names: \"GPS\" (required: the transmitters lnss models) and "
                                   "optionally \"Galileo\"";
      const toml::array* a = n->as_array();
      bool gps = false;
      if (!a) r.problem("systems", n, expected, "got a value that is not an array");
      else
        for (const toml::node& e : *a) {
          const auto v = e.value<std::string>();
          if (v && *v == "GPS") gps = true;
          else if (v && *v == "Galileo") s.constellation.galileo = true;
          else r.problem("systems", &e, expected, v ? "got \"" + *v + "\"" : "an entry is not a string");
        }
      if (a && !gps) r.problem("systems", n, expected, "\"GPS\" is missing");
      if (s.constellation.galileo && (s.constellation.source == Src::Yuma || s.constellation.source == Src::Sem))
        r.problem("systems", n, "Galileo only with source = \"tle\", \"rinex\" or \"sp3\"",
                  "a GPS almanac has no Galileo satellites");
    }
    r.finish();
  } else {
    top.problem("constellation", nullptr, "a [constellation] table", "it is missing");
  }

  if (const toml::table* t = top.optTable("propagation")) {
    TableReader r(*t, "propagation", name, problems);
    PropagationChoice& p = s.propagation;
    const std::string model = r.optString("model").value_or("numerical");
    if (model == "numerical") p.model = PropagationChoice::Model::Numerical;
    else if (model == "two-body") p.model = PropagationChoice::Model::TwoBody;
    else r.problem("model", r.get("model"), "\"numerical\" or \"two-body\"", "got \"" + model + "\"");
    if (r.has("gravity_file")) {
      if (auto f = r.optPath("gravity_file", base_dir, data_dirs)) p.gravity_file = *f;
    }
    if (auto n = r.optNumber("gravity_degree", 0, 200, "a degree 0..200")) p.gravity_degree = static_cast<int>(*n);
    if (auto n = r.optNumber("gravity_order", 0, 200, "an order 0..200")) p.gravity_order = static_cast<int>(*n);
    if (p.gravity_degree && p.gravity_order && *p.gravity_order > *p.gravity_degree)
      r.problem("gravity_order", r.get("gravity_order"), "an order <= the degree");
    p.earth_third_body = r.optBool("earth_third_body").value_or(true);
    p.sun_third_body = r.optBool("sun_third_body").value_or(true);
    p.solar_radiation_pressure = r.optBool("solar_radiation_pressure").value_or(false);
    p.srp_area_m2 = r.optNumber("srp_area_m2", 0.0, 1e4, "an area 0..1e4 m^2").value_or(p.srp_area_m2);
    p.mass_kg = r.optNumber("mass_kg", 1e-3, 1e6, "a mass 1e-3..1e6 kg").value_or(p.mass_kg);
    p.reflectivity_cr = r.optNumber("reflectivity_cr", 0.0, 2.0, "a reflectivity coefficient 0..2").value_or(p.reflectivity_cr);
    p.abs_tol_m = r.optNumber("abs_tol_m", 1e-9, 1e3, "an absolute tolerance 1e-9..1e3 m").value_or(p.abs_tol_m);
    p.rel_tol = r.optNumber("rel_tol", 1e-15, 1e-3, "a relative tolerance 1e-15..1e-3").value_or(p.rel_tol);
    p.output_step = Duration::seconds(r.optNumber("output_step_s", 1.0, 86400.0, "a step 1..86400 s").value_or(60.0));
    const std::string integrator = r.optString("integrator").value_or("auto");
    if (integrator == "auto") p.integrator = PropagationChoice::Integrator::Auto;
    else if (integrator == "rkf78") p.integrator = PropagationChoice::Integrator::Rkf78;
    else if (integrator == "abm") p.integrator = PropagationChoice::Integrator::Abm;
    else r.problem("integrator", r.get("integrator"), "\"auto\", \"rkf78\" or \"abm\"", "got \"" + integrator + "\"");
    if (r.has("abm_step_s"))
      p.abm_step_s = r.optNumber("abm_step_s", 1e-3, 86400.0, "a step 1e-3..86400 s").value_or(p.abm_step_s);
    r.finish();
  }

  if (const toml::table* t = top.optTable("shapes")) {
    TableReader r(*t, "shapes", name, problems);
    ShapesChoice& sh = s.shapes;
    sh.earth_grazing_altitude_m = r.optNumber("earth_grazing_altitude_km", 0.0, 2000.0, "a grazing altitude 0..2000 km").value_or(0.0) * units::kKilometre;
    if (auto n = r.optNumber("earth_mesh_level", 0, 8, "an icosphere level 0..8")) sh.earth_mesh_level = static_cast<int>(*n);
    const std::string moon = r.optString("moon").value_or("sphere");
    if (moon == "sphere") sh.moon = ShapesChoice::Moon::Sphere;
    else if (moon == "dem") sh.moon = ShapesChoice::Moon::Dem;
    else if (moon == "mesh") sh.moon = ShapesChoice::Moon::Mesh;
    else r.problem("moon", r.get("moon"), "\"sphere\", \"dem\" or \"mesh\"", "got \"" + moon + "\"");
    if (auto n = r.optNumber("moon_mesh_level", 0, 8, "an icosphere level 0..8")) sh.moon_mesh_level = static_cast<int>(*n);
    if (r.has("moon_dem")) {
      sh.moon_dem = r.optPathList("moon_dem", base_dir, data_dirs, "the PDS3 label (.LBL) of a DEM");
    } else if (sh.moon == ShapesChoice::Moon::Dem) {
      r.problem("moon_dem", nullptr, "the PDS3 label (.LBL) of the DEM, or an array of them (a global grid and polar caps)",
                "moon = \"dem\" needs it");
    }
    if (auto n = r.optNumber("moon_dem_decimation", 1, 64, "a decimation 1..64")) sh.moon_dem_decimation = static_cast<int>(*n);
    if (r.has("moon_mesh")) {
      if (auto f = r.optPath("moon_mesh", base_dir, data_dirs)) sh.moon_mesh = *f;
    } else if (sh.moon == ShapesChoice::Moon::Mesh) {
      r.problem("moon_mesh", nullptr, "a mesh file (OBJ, PLY, STL, glTF/GLB)", "moon = \"mesh\" needs it");
    }
    const std::string units_name = r.optString("moon_mesh_units").value_or("m");
    if (units_name == "m") sh.moon_mesh_unit_m = 1.0;
    else if (units_name == "km") sh.moon_mesh_unit_m = units::kKilometre;
    else r.problem("moon_mesh_units", r.get("moon_mesh_units"), "\"m\" or \"km\"", "got \"" + units_name + "\"");
    sh.moon_mesh_frame = parseFrame(r, "moon_mesh_frame", FrameId::MoonME, {FrameId::MoonME, FrameId::MoonPA});
    r.finish();
  }

  if (const toml::table* t = top.optTable("receiver")) {
    TableReader r(*t, "receiver", name, problems);
    link::ReceiverSettings& rx = s.receiver;
    rx.boresight_gain_dbi = r.optNumber("boresight_gain_dbi", -20.0, 80.0, "a gain -20..80 dBi").value_or(rx.boresight_gain_dbi);
    rx.beamwidth_3db_deg = r.optNumber("beamwidth_3db_deg", 1e-3, 180.0, "a 3 dB beamwidth in (0, 180] deg").value_or(rx.beamwidth_3db_deg);
    rx.sidelobe_floor_dbi = r.optNumber("sidelobe_floor_dbi", -100.0, 80.0, "a floor -100..80 dBi").value_or(rx.sidelobe_floor_dbi);
    if (r.has("pattern_file"))
      if (auto f = r.optPath("pattern_file", base_dir, data_dirs)) rx.pattern_file = f->string();
    rx.system_noise_temperature_k = r.optNumber("system_noise_temperature_k", 1.0, 1e5, "a temperature 1..1e5 K").value_or(rx.system_noise_temperature_k);
    rx.losses_db = r.optNumber("losses_db", 0.0, 30.0, "losses 0..30 dB").value_or(rx.losses_db);
    rx.cn0_threshold_dbhz = r.optNumber("cn0_threshold_dbhz", 0.0, 60.0, "a threshold 0..60 dB-Hz").value_or(rx.cn0_threshold_dbhz);
    rx.galileo_cn0_threshold_dbhz = r.optNumber("galileo_cn0_threshold_dbhz", 0.0, 60.0, "a threshold 0..60 dB-Hz");
    if (rx.galileo_cn0_threshold_dbhz && !s.constellation.galileo)
      r.problem("galileo_cn0_threshold_dbhz", r.get("galileo_cn0_threshold_dbhz"),
                "a Galileo threshold only in a scene whose [constellation] systems lists \"Galileo\"", "the constellation is GPS only");
    rx.min_track_duration_s = r.optNumber("min_track_duration_s", 0.0, 86400.0, "a duration 0..86400 s").value_or(rx.min_track_duration_s);
    r.finish();
  }

  // [gps_antennas] and [galileo_antennas]: a block model file, per-block pattern overrides and a
  // power offset, each table over its own system's blocks.
  auto readAntennas = [&](const char* table, std::span<const gnss::GpsBlock> blocks, GpsAntennaChoice& g) {
    const toml::table* t = top.optTable(table);
    if (!t) return false;
    TableReader r(*t, table, name, problems);
    if (r.has("model"))
      if (auto f = r.optPath("model", base_dir, data_dirs)) g.model_file = *f;
    g.tx_power_offset_db = r.optNumber("tx_power_offset_db", -30.0, 30.0, "an offset -30..30 dB").value_or(0.0);
    for (const gnss::GpsBlock b : blocks) {
      const std::string block(gnss::toString(b));
      const toml::node* n = r.get(block);
      if (!n) continue;
      const toml::table* bt = n->as_table();
      if (!bt) {
        r.problem(block, n, "a table {pattern_file = \"...\", offset_db = 0.0}");
        continue;
      }
      TableReader br(*bt, std::string(table) + "." + block, name, problems);
      GpsAntennaChoice::Override o;
      if (auto f = br.optPath("pattern_file", base_dir, data_dirs)) o.pattern_file = *f;
      else if (!br.has("pattern_file")) br.problem("pattern_file", nullptr, "a pattern file", "the key is missing");
      o.offset_db = br.optNumber("offset_db", -30.0, 30.0, "an offset -30..30 dB").value_or(0.0);
      br.finish();
      g.overrides[b] = o;
    }
    r.finish();
    return true;
  };
  readAntennas("gps_antennas", gnss::kModelledGpsBlocks, s.gps_antennas);
  if (readAntennas("galileo_antennas", gnss::kModelledGalileoBlocks, s.galileo_antennas) && !s.constellation.galileo)
    top.problem("galileo_antennas", top.get("galileo_antennas"),
                "a Galileo transmit model only in a scene whose [constellation] systems lists \"Galileo\"",
                "the constellation is GPS only");

  if (const toml::table* t = top.optTable("error_model")) {
    TableReader r(*t, "error_model", name, problems);
    const std::string model = r.optString("name").value_or("paper");
    std::string list;
    for (const std::string& m : timing::namedErrorModels()) list += (list.empty() ? "\"" : ", \"") + m + "\"";
    try {
      s.error_model = timing::ErrorModel::named(model);
    } catch (const UsageError&) {
      r.problem("name", r.get("name"), "one of " + list, "got \"" + model + "\"");
    }
    timing::ErrorModel& e = s.error_model;
    e.gps_range_m.sigma = r.optNumber("gps_sigma_m", 0.0, 1e4, "a sigma 0..1e4 m").value_or(e.gps_range_m.sigma);
    e.gps_range_m.tau_s = r.optNumber("gps_tau_s", 1e-3, 1e8, "a correlation time 1e-3..1e8 s").value_or(e.gps_range_m.tau_s);
    e.lnss_position_m.sigma =
        r.optNumber("lnss_position_sigma_m", 0.0, 1e4, "a sigma 0..1e4 m").value_or(e.lnss_position_m.sigma);
    e.lnss_position_m.tau_s =
        r.optNumber("lnss_position_tau_s", 1e-3, 1e8, "a correlation time 1e-3..1e8 s").value_or(e.lnss_position_m.tau_s);
    for (auto [key, g] : {std::pair{"gps", &e.gps_range_m}, std::pair{"lnss_position", &e.lnss_position_m}})
      if (g->sigma > 0.0 && !(g->tau_s > 0.0))
        r.problem(std::string(key) + "_tau_s", nullptr, "a correlation time > 0 s with " + std::string(key) + "_sigma_m > 0",
                  "the key is missing");
    if (auto rel = r.optString("relativity")) {
      if (*rel == "not-simulated") e.relativity = timing::RelativityHandling::NotSimulated;
      else if (*rel == "ignored") e.relativity = timing::RelativityHandling::Ignored;
      else if (*rel == "modelled") e.relativity = timing::RelativityHandling::Modelled;
      else r.problem("relativity", r.get("relativity"), "\"not-simulated\", \"ignored\" or \"modelled\"", "got \"" + *rel + "\"");
    }
    if (auto h = r.optString("correlated_handling")) {
      if (*h == "consider") e.handling = timing::CorrelatedHandling::Consider;
      else if (*h == "white") e.handling = timing::CorrelatedHandling::White;
      else r.problem("correlated_handling", r.get("correlated_handling"), "\"consider\" or \"white\"", "got \"" + *h + "\"");
    }
    if (auto n = r.optNumber("clock_states", 2, 3, "2 (bias, drift) or 3 (+ drift rate)")) {
      if (*n != std::floor(*n)) r.problem("clock_states", r.get("clock_states"), "2 or 3");
      s.clock_states = static_cast<int>(*n);
    }
    r.finish();
  }

  forEachTable(top, "lnss", "an array of tables [[lnss]]", [&](const toml::table& t, const std::string& where) {
    TableReader r(t, where, name, problems);
    readLnss(r, s.scenario, s.lnss.emplace_back(), base_dir, data_dirs);
  });
  // [[lnss_walker]]: a Walker T/P/F constellation of one Keplerian orbit type (Walker 1984,
  // "Satellite constellations", J. Br. Interplanet. Soc. 37): P planes RAAN_p = raan_deg +
  // 360 p / P, T / P satellites per plane at M = mean_anomaly_deg + 360 s / (T / P) + 360 F p / T,
  // named NAME-p-s (1-based). Each becomes an [[lnss]] keplerian satellite.
  forEachTable(top, "lnss_walker", "an array of tables [[lnss_walker]]", [&](const toml::table& wt, const std::string& where) {
    TableReader w(wt, where, name, problems);
    const int total = static_cast<int>(w.requireNumber("satellites", 1, 1000, "a satellite count T in [1, 1000]"));
    const int planes = static_cast<int>(w.requireNumber("planes", 1, 1000, "a plane count P in [1, T] dividing T"));
    const int phasing = static_cast<int>(w.optNumber("phasing", 0, 999, "a phasing F in [0, P - 1]").value_or(0));
    const std::string prefix = w.requireString("name", "a name prefix such as \"ELFO\"");
    const double raan0 = w.optNumber("raan_deg", -360.0, 360.0, "a RAAN in [-360, 360] deg").value_or(0.0);
    const double ma0 = w.optNumber("mean_anomaly_deg", -360.0, 360.0, "a mean anomaly in [-360, 360] deg").value_or(0.0);
    bool ok = true;
    if (planes < 1 || total < planes || total % planes != 0) {
      w.problem("planes", w.get("planes"), "a plane count P in [1, T] that divides T = " + std::to_string(total));
      ok = false;
    }
    if (phasing < 0 || phasing >= std::max(planes, 1)) {
      w.problem("phasing", w.get("phasing"), "a phasing F in [0, P - 1]");
      ok = false;
    }
    for (const char* k : {"semi_major_axis_km", "altitude_km", "eccentricity", "inclination_deg", "arg_periapsis_deg",
                          "frame", "epoch", "orbit"})
      w.get(k);  // read below, per satellite
    w.finish();
    if (!ok) return;
    const int per_plane = total / planes;
    for (int p = 0; p < planes; ++p)
      for (int q = 0; q < per_plane; ++q) {
        toml::table t = wt;
        for (const char* k : {"satellites", "planes", "phasing"}) t.erase(k);
        t.insert_or_assign("orbit", "keplerian");
        t.insert_or_assign("name", prefix + "-" + std::to_string(p + 1) + "-" + std::to_string(q + 1));
        t.insert_or_assign("raan_deg", std::fmod(raan0 + 360.0 * p / planes, 360.0));
        t.insert_or_assign("mean_anomaly_deg",
                           std::fmod(ma0 + 360.0 * q / per_plane + 360.0 * phasing * p / total, 360.0));
        TableReader r(t, where, name, problems);
        readLnss(r, s.scenario, s.lnss.emplace_back(), base_dir, data_dirs);
      }
  });
  // [[lnss_family]]: a sweep of Keplerian orbits (issue 20): every element given as a number or
  // an array of numbers; the family is their Cartesian product (the last key varying fastest),
  // each a keplerian [[lnss]] named NAME, then "_<key><value>" for every swept key (e.g.
  // ELFO_e0.6_i57), at most 1000 orbits.
  forEachTable(top, "lnss_family", "an array of tables [[lnss_family]]", [&](const toml::table& ft, const std::string& where) {
    TableReader f(ft, where, name, problems);
    const std::string prefix = f.requireString("name", "a name prefix such as \"ELFO\"");
    struct Axis {
      const char* key;
      const char* tag;
      std::vector<double> values;
    };
    std::vector<Axis> axes;
    bool ok = true;
    for (const auto& [key, tag] : {std::pair{"semi_major_axis_km", "a"}, std::pair{"altitude_km", "alt"},
                                   std::pair{"eccentricity", "e"}, std::pair{"inclination_deg", "i"},
                                   std::pair{"arg_periapsis_deg", "w"}, std::pair{"raan_deg", "raan"},
                                   std::pair{"mean_anomaly_deg", "M"}}) {
      const toml::node* v = f.get(key);
      const toml::array* va = v ? v->as_array() : nullptr;
      if (!va) continue;
      Axis ax{key, tag, {}};
      for (const toml::node& x : *va) {
        const auto d = x.value<double>();
        if (!d) {
          f.problem(key, &x, "numbers (one value, or an array of values to sweep)", "an entry is not a number");
          ok = false;
          break;
        }
        ax.values.push_back(*d);
      }
      if (ax.values.empty()) {
        f.problem(key, v, "a non-empty array of values to sweep");
        ok = false;
      }
      axes.push_back(std::move(ax));
    }
    for (const char* k : {"frame", "epoch", "orbit"}) f.get(k);  // read below, per orbit
    f.finish();
    std::size_t count = 1;
    for (const Axis& ax : axes) count *= std::max<std::size_t>(ax.values.size(), 1);
    if (count > 1000) {
      f.problem("name", ft.get("name"), "a family of at most 1000 orbits (the product of the swept arrays)", "got " + std::to_string(count));
      ok = false;
    }
    if (!ok) return;
    for (std::size_t k = 0; k < count; ++k) {
      toml::table t = ft;
      std::string orbit_name = prefix;
      std::size_t rest = k;
      for (std::size_t a = axes.size(); a-- > 0;) {  // the last key fastest
        const Axis& ax = axes[a];
        const double v = ax.values[rest % ax.values.size()];
        rest /= ax.values.size();
        t.insert_or_assign(ax.key, v);
      }
      for (const Axis& ax : axes) {
        char buf[48];
        std::snprintf(buf, sizeof buf, "_%s%g", ax.tag, t[ax.key].value<double>().value_or(0.0));
        orbit_name += buf;
      }
      t.insert_or_assign("orbit", "keplerian");
      t.insert_or_assign("name", orbit_name);
      TableReader r(t, where, name, problems);
      readLnss(r, s.scenario, s.lnss.emplace_back(), base_dir, data_dirs);
    }
  });
  forEachTable(top, "users", "an array of tables [[users]] (name, lat_deg, lon_deg, height_m, elevation_mask_deg)",
               [&](const toml::table& ut, const std::string& where) {
    TableReader r(ut, where, name, problems);
    UserSite& u = s.users.emplace_back();
    u.name = r.optString("name").value_or("");
    if (u.name.empty() || u.name.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_-") != std::string::npos)
      r.problem("name", r.get("name"), "a site name of letters, digits, '_' and '-' (it names the site's series file)",
                u.name.empty() ? "the key is missing or empty" : "got \"" + u.name + "\"");
    u.lat_deg = r.requireNumber("lat_deg", -90.0, 90.0, "a latitude in [-90, 90] deg");
    u.lon_deg = r.requireNumber("lon_deg", -360.0, 360.0, "a longitude in [-360, 360] deg");
    u.height_m = r.optNumber("height_m", -10e3, 1e6, "a height in [-10 km, 1000 km]").value_or(u.height_m);
    u.elevation_mask_deg = r.optNumber("elevation_mask_deg", 0.0, 89.999, "a mask in [0, 90) deg").value_or(u.elevation_mask_deg);
    r.finish();
  });
  if (const toml::table* t = top.optTable("user_grid")) {
    TableReader r(*t, "user_grid", name, problems);
    UserGrid& g = s.user_grid;
    g.enabled = true;
    g.lat_min_deg = r.optNumber("lat_min_deg", -90.0, 90.0, "a latitude in [-90, 90] deg").value_or(g.lat_min_deg);
    g.lat_max_deg = r.optNumber("lat_max_deg", -90.0, 90.0, "a latitude in [-90, 90] deg").value_or(g.lat_max_deg);
    g.lon_min_deg = r.optNumber("lon_min_deg", -360.0, 360.0, "a longitude in [-360, 360] deg").value_or(g.lon_min_deg);
    g.lon_max_deg = r.optNumber("lon_max_deg", -360.0, 720.0, "a longitude in [-360, 720] deg").value_or(g.lon_max_deg);
    g.spacing_km = r.optNumber("spacing_km", 0.1, 5000.0, "a spacing in [0.1, 5000] km").value_or(g.spacing_km);
    g.height_m = r.optNumber("height_m", -10e3, 1e6, "a height in [-10 km, 1000 km]").value_or(g.height_m);
    g.elevation_mask_deg = r.optNumber("elevation_mask_deg", 0.0, 89.999, "a mask in [0, 90) deg").value_or(g.elevation_mask_deg);
    if (g.lat_min_deg > g.lat_max_deg) r.problem("lat_min_deg", r.get("lat_min_deg"), "lat_min_deg <= lat_max_deg");
    if (!(g.lon_max_deg > g.lon_min_deg && g.lon_max_deg - g.lon_min_deg <= 360.0))
      r.problem("lon_max_deg", r.get("lon_max_deg"), "lon_min_deg < lon_max_deg <= lon_min_deg + 360");
    r.finish();
  }
  if (const toml::table* t = top.optTable("coverage")) {
    TableReader r(*t, "coverage", name, problems);
    CoverageChoice& c = s.coverage;
    c.clock = r.optString("clock").value_or(c.clock);
    c.m = static_cast<int>(r.optNumber("m", 1.0, 1e6, "an update-rate multiple m >= 1").value_or(c.m));
    c.uere_m = r.optNumber("uere_m", 1e-3, 1e6, "a UERE in [1 mm, 1000 km]");
    r.finish();
  }
  top.finish();
  if (!problems.empty()) throw InputError::combine(problems);
  s.validate();
  return s;
}

SceneSettings loadScene(const fs::path& file, const std::vector<fs::path>& data_dirs) {
  return parseScene(readFileText(file, "a readable scene file"), file.string(), file.parent_path().empty() ? fs::path(".") : file.parent_path(), data_dirs);
}

}  // namespace lnss::scene
