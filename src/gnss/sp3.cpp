// sp3.cpp — SP3-c/d reader and Lagrange table (see sp3.hpp).
//
// Layout (SP3-c, Hilla 2010; SP3-d, IGS 2016): header line 1 "#cP" / "#dV" with the first epoch
// and the number of epochs, line 2 "##" with GPS week, seconds of week and interval, '+'
// satellite-list lines, '++' accuracies, '%c' (time system in columns 10-12), '%f', '%i', and
// comment lines; then per epoch a '*' line and one 'P' (and optional 'V') line per satellite:
// columns 5-18, 19-32, 33-46 x y z [km] (V: [dm/s]), 47-60 clock [µs] (V: [1e-4 µs/s]).
#include "lnss/gnss/sp3.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "lnss/core/error.hpp"
#include "lnss/core/interpolation.hpp"
#include "lnss/core/text.hpp"
#include "lnss/core/units.hpp"
#include "orbit_text.hpp"

namespace lnss::gnss {

namespace {

constexpr double kDecimetre = 0.1 * units::kMetre;                 //!< [m/dm], SP3 velocities
constexpr double kSp3ClockRateUnit_sps = 1e-4 * units::kMicrosecond;  //!< [s/s], SP3 V clock rate
constexpr double kMissingClock = 999999.0;  //!< clock values >= this mean "missing" (999999.999999)
constexpr double kBeidouMinusGps_s = -14.0;  //!< BDT = GPST - 14 s
constexpr double kGlonassMinusUtc_s = 3.0 * units::kHour;  //!< GLONASS time = UTC(SU) + 3 h

std::string quoted(std::string_view s) {
  constexpr std::size_t kMaxShown = 40;
  std::string out = "got '" + std::string(s.substr(0, kMaxShown));
  if (s.size() > kMaxShown) out += "...";
  return out + "'";
}

int intField(std::string_view line, std::size_t start, std::size_t width, const std::string& source,
             std::size_t number, const char* name, int lo, int hi) {
  const std::string_view text = detail::column(line, start, width);
  const std::optional<int> v = detail::parseInt(text);
  if (!v || *v < lo || *v > hi) {
    throw InputError(source, number, name,
                     "an integer in " + std::to_string(lo) + ".." + std::to_string(hi), quoted(text));
  }
  return *v;
}

double realField(std::string_view line, std::size_t start, std::size_t width,
                 const std::string& source, std::size_t number, const char* name) {
  const std::string_view text = detail::column(line, start, width);
  const std::optional<double> v = detail::parseDouble(text);
  if (!v) throw InputError(source, number, name, "a number", quoted(text));
  return *v;
}

//! Normalises a satellite id: "G01" stays, " 1" / "G 1" -> "G01"; nullopt if not an id.
std::optional<std::string> satelliteId(std::string_view text) {
  if (text.size() != 3) return std::nullopt;
  const char system = text[0] == ' ' ? 'G' : text[0];
  if (!(system >= 'A' && system <= 'Z')) return std::nullopt;
  const std::optional<int> prn = detail::parseInt(text.substr(1));
  if (!prn || *prn < 1 || *prn > 99) return std::nullopt;
  std::string id(1, system);
  id += static_cast<char>('0' + *prn / 10);
  id += static_cast<char>('0' + *prn % 10);
  return id;
}

//! "YYYY MM DD hh mm ss.ssssssss" at `start` (line 1 columns 4-31, '*' line columns 4-31).
Epoch calendarField(std::string_view line, std::size_t start, const std::string& time_system,
                    const std::string& source, std::size_t number) {
  CalendarDate d{};
  d.year = intField(line, start, 4, source, number, "year", 1900, 2200);
  d.month = intField(line, start + 5, 2, source, number, "month", 1, 12);
  d.day = intField(line, start + 8, 2, source, number, "day", 1, 31);
  d.hour = intField(line, start + 11, 2, source, number, "hour", 0, 23);
  d.minute = intField(line, start + 14, 2, source, number, "minute", 0, 59);
  d.second = realField(line, start + 17, 11, source, number, "second");
  if (!(d.second >= 0.0 && d.second < 60.0)) {
    throw InputError(source, number, "second", "seconds in [0, 60)");
  }
  try {
    if (time_system == "TAI") return Epoch::fromCalendar(d, TimeScale::TAI);
    if (time_system == "UTC") return Epoch::fromCalendar(d, TimeScale::UTC);
    if (time_system == "GLO") {
      return Epoch::fromCalendar(d, TimeScale::UTC) - Duration::seconds(kGlonassMinusUtc_s);
    }
    if (time_system == "BDT") {
      return Epoch::fromCalendar(d, TimeScale::GPST) - Duration::seconds(kBeidouMinusGps_s);
    }
    return Epoch::fromCalendar(d, TimeScale::GPST);  // GPS, GAL, QZS, unspecified
  } catch (const InputError& e) {
    throw InputError(source, number, "epoch", "a valid calendar date", e.what());
  }
}

}  // namespace

Sp3File parseSp3(std::string_view text, const std::string& source) {
  const std::vector<detail::TextLine> lines = detail::splitLines(text);
  Sp3File f;
  if (lines.empty() || lines[0].text.size() < 3 || lines[0].text[0] != '#') {
    throw InputError(source, 1, "version", "an SP3 header line 1 starting '#c' or '#d'");
  }
  const std::string_view l1 = lines[0].text;
  f.version = l1[1];
  if (f.version != 'c' && f.version != 'd') {
    throw InputError(source, 1, "version", "SP3 version 'c' or 'd' (column 2)", quoted(l1.substr(0, 3)));
  }
  f.data_flag = l1[2];
  if (f.data_flag != 'P' && f.data_flag != 'V') {
    throw InputError(source, 1, "position/velocity flag", "'P' or 'V' (column 3)", quoted(l1.substr(0, 3)));
  }
  f.declared_epochs = intField(l1, 32, 7, source, 1, "number of epochs", 1, 10000000);
  f.coordinate_system = std::string(text::trim(detail::column(l1, 46, 5)));
  f.agency = std::string(text::trim(detail::column(l1, 56, 4)));

  std::size_t i = 1;
  bool have_line2 = false;
  bool have_time_system = false;
  int declared_satellites = -1;
  std::size_t line1_index = 0;
  for (; i < lines.size(); ++i) {
    const std::string_view line = lines[i].text;
    const std::size_t number = lines[i].number;
    if (line.starts_with("* ") || line == "*" || line.starts_with("EOF")) break;
    if (line.starts_with("##")) {
      const double interval_s = realField(line, 24, 14, source, number, "epoch interval");
      if (!(interval_s > 0.0 && interval_s <= units::kDay)) {
        throw InputError(source, number, "epoch interval", "seconds in (0, 86400]");
      }
      f.interval = Duration::seconds(interval_s);
      have_line2 = true;
    } else if (line.starts_with("++")) {
      continue;  // accuracy exponents
    } else if (line.starts_with("+")) {
      if (declared_satellites < 0) {
        declared_satellites = intField(line, 3, 3, source, number, "number of satellites", 0, 999);
      }
      for (std::size_t k = 0; k < 17; ++k) {
        const std::string_view id = detail::column(line, 9 + 3 * k, 3);
        if (id.size() < 3 || text::trim(id) == "0" || text::trim(id).empty()) continue;
        const std::optional<std::string> sat = satelliteId(id);
        if (!sat) throw InputError(source, number, "satellite id", "an id like 'G01'", quoted(id));
        if (f.header_satellites.size() < static_cast<std::size_t>(declared_satellites)) {
          f.header_satellites.push_back(*sat);
        }
      }
    } else if (line.starts_with("%c")) {
      if (!have_time_system) {
        const std::string ts(text::trim(detail::column(line, 9, 3)));
        f.time_system = ts == "ccc" || ts.empty() ? "GPS" : ts;
        static constexpr std::string_view kKnown[] = {"GPS", "GAL", "QZS", "TAI", "UTC", "BDT", "GLO", "IRN"};
        if (std::find(std::begin(kKnown), std::end(kKnown), f.time_system) == std::end(kKnown)) {
          throw InputError(source, number, "time system", "GPS, GAL, QZS, IRN, TAI, UTC, BDT or GLO",
                           quoted(f.time_system));
        }
        have_time_system = true;
      }
    } else if (line.starts_with("%") || line.starts_with("/*") || text::trim(line).empty()) {
      continue;
    } else {
      throw InputError(source, number, "header line", "a '#', '##', '+', '++', '%', '/*' line",
                       quoted(line));
    }
  }
  if (!have_line2) throw InputError(source, 2, "##", "header line 2 ('##' week, seconds, interval)");
  if (!have_time_system) f.time_system = "GPS";
  if (declared_satellites >= 0 && f.header_satellites.size() != static_cast<std::size_t>(declared_satellites)) {
    throw InputError(source, 3, "number of satellites",
                     std::to_string(declared_satellites) + " ids on the '+' lines",
                     "found " + std::to_string(f.header_satellites.size()));
  }
  f.start = calendarField(l1, 3, f.time_system, source, lines[line1_index].number);

  bool have_eof = false;
  std::size_t eof_line = 0;
  for (; i < lines.size(); ++i) {
    const std::string_view line = lines[i].text;
    const std::size_t number = lines[i].number;
    if (line.starts_with("EOF")) {
      have_eof = true;
      eof_line = number;
      break;
    }
    if (line.starts_with("*")) {
      const Epoch t = calendarField(line, 3, f.time_system, source, number);
      if (!f.epochs.empty() && !(t > f.epochs.back())) {
        throw InputError(source, number, "epoch", "epochs in increasing order");
      }
      f.epochs.push_back(t);
      continue;
    }
    if (line.starts_with("EP") || line.starts_with("EV") || line.starts_with("/*") ||
        text::trim(line).empty()) {
      continue;
    }
    const bool position = line.starts_with("P");
    const bool velocity = line.starts_with("V");
    if (!position && !velocity) {
      throw InputError(source, number, "record type", "'*', 'P', 'V', 'EP', 'EV' or 'EOF'", quoted(line));
    }
    if (f.epochs.empty()) {
      throw InputError(source, number, "epoch", "a '*' epoch line before the first record");
    }
    const std::optional<std::string> sat = satelliteId(detail::column(line, 1, 3));
    if (!sat) throw InputError(source, number, "satellite id", "an id like 'G01'", quoted(detail::column(line, 1, 3)));
    const Eigen::Vector3d xyz(realField(line, 4, 14, source, number, "x"),
                              realField(line, 18, 14, source, number, "y"),
                              realField(line, 32, 14, source, number, "z"));
    const std::string_view clock_text = detail::column(line, 46, 14);
    double clock = std::numeric_limits<double>::quiet_NaN();
    if (!text::trim(clock_text).empty()) {
      const std::optional<double> c = detail::parseDouble(clock_text);
      if (!c) throw InputError(source, number, "clock", "a number", quoted(clock_text));
      if (*c < kMissingClock) clock = *c;
    }
    auto& series = f.satellites[*sat];
    if (position) {
      if (!series.empty() && series.back().epoch == f.epochs.back()) {
        throw InputError(source, number, "satellite id", "one P record per satellite and epoch",
                         *sat + " appears twice");
      }
      if (xyz.x() == 0.0 && xyz.y() == 0.0 && xyz.z() == 0.0) continue;  // missing position
      Sp3Record r;
      r.epoch = f.epochs.back();
      r.position_m = xyz * units::kKilometre;
      r.clock_s = clock * units::kMicrosecond;
      series.push_back(r);
    } else if (!series.empty() && series.back().epoch == f.epochs.back()) {
      Sp3Record& r = series.back();
      r.has_velocity = true;
      r.velocity_mps = xyz * kDecimetre;
      (void)kSp3ClockRateUnit_sps;  // clock rates are read but not kept
    }
  }
  if (!have_eof) {
    throw InputError(source, lines.empty() ? 0 : lines.back().number, "EOF",
                     "an 'EOF' line ending the file", "the file is truncated");
  }
  if (f.epochs.size() != static_cast<std::size_t>(f.declared_epochs)) {
    throw InputError(source, eof_line, "number of epochs",
                     std::to_string(f.declared_epochs) + " epochs as header line 1 declares",
                     "found " + std::to_string(f.epochs.size()));
  }
  for (auto it = f.satellites.begin(); it != f.satellites.end();) {
    it = it->second.empty() ? f.satellites.erase(it) : std::next(it);
  }
  return f;
}

Sp3File readSp3(const std::string& path) { return parseSp3(detail::readWholeFile(path), path); }

PosVel lagrangeInterpolate(std::span<const double> nodes_s, std::span<const Eigen::Vector3d> values,
                           double t_s) {
  const std::size_t n = std::min(nodes_s.size(), values.size());
  if (n > interp::kMaxLagrangePoints) throw UsageError("lagrangeInterpolate: more than 33 nodes");
  std::array<double, interp::kMaxLagrangePoints> l, dl;
  interp::lagrangeBasis(nodes_s.first(n), t_s, l, dl);
  PosVel out;
  for (std::size_t j = 0; j < n; ++j) {
    out.position_m += l[j] * values[j];
    out.velocity_mps += dl[j] * values[j];
  }
  return out;
}

Sp3Table::Sp3Table(const Sp3File& file, Sp3TableOptions options)
    : origin_(file.start), interval_s_(file.interval.toSeconds()), options_(options) {
  if (options_.window_points < 2 || options_.window_points > 20) {
    throw UsageError("Sp3TableOptions::window_points must be in 2..20");
  }
  for (const auto& [name, records] : file.satellites) {
    Series s;
    s.t_s.reserve(records.size());
    s.r_m.reserve(records.size());
    for (const Sp3Record& r : records) {
      s.t_s.push_back((r.epoch - origin_).toSeconds());
      s.r_m.push_back(r.position_m);
    }
    series_.emplace(name, std::move(s));
  }
}

const Sp3Table::Series& Sp3Table::series(std::string_view sat) const {
  const auto it = series_.find(sat);
  if (it == series_.end()) {
    throw CoverageError("SP3 table", std::string(sat), "satellite not in the file");
  }
  return it->second;
}

PosVel Sp3Table::stateEcef(int prn, const Epoch& t) const {
  if (prn < 1 || prn > 99) throw CoverageError("SP3 table", "PRN " + std::to_string(prn), "no such PRN");
  std::string id(1, options_.system);
  id += static_cast<char>('0' + prn / 10);
  id += static_cast<char>('0' + prn % 10);
  return stateEcef(id, t);
}

PosVel Sp3Table::stateEcef(std::string_view sat, const Epoch& t) const {
  const Series& s = series(sat);
  const double t_s = (t - origin_).toSeconds();
  const std::size_t n = s.t_s.size();
  auto coverage = [&](const std::string& why) {
    return CoverageError("SP3 table " + std::string(sat), t.toIso8601(TimeScale::GPST) + " GPST", why);
  };
  if (n == 0 || t_s < s.t_s.front() || t_s > s.t_s.back()) {
    throw coverage(n == 0 ? "no nodes"
                          : "nodes span " + (origin_ + Duration::seconds(s.t_s.front())).toIso8601(TimeScale::GPST) +
                                " to " + (origin_ + Duration::seconds(s.t_s.back())).toIso8601(TimeScale::GPST) + " GPST");
  }
  const std::size_t points = std::min(n, static_cast<std::size_t>(options_.window_points));
  // Window centred on t: `points` consecutive nodes, half before and half after, clamped.
  const auto upper = static_cast<std::size_t>(std::upper_bound(s.t_s.begin(), s.t_s.end(), t_s) - s.t_s.begin());
  std::size_t first = upper > points / 2 ? upper - points / 2 : 0;
  first = std::min(first, n - points);
  if (points == 1) {
    if (t_s != s.t_s[first]) throw coverage("a single node");
    return {s.r_m[first], Eigen::Vector3d::Zero()};
  }
  const double max_gap_s = options_.max_gap_intervals * interval_s_;
  for (std::size_t k = first + 1; k < first + points; ++k) {
    if (s.t_s[k] - s.t_s[k - 1] > max_gap_s) throw coverage("data gap in the SP3 nodes");
  }
  // Evaluate in a scaled time (node spacing ~1) centred on the window, for conditioning.
  const double centre_s = s.t_s[first + points / 2];
  const double scale_s = interval_s_ > 0.0 ? interval_s_ : 1.0;
  std::array<double, interp::kMaxLagrangePoints> tau;
  for (std::size_t k = 0; k < points; ++k) tau[k] = (s.t_s[first + k] - centre_s) / scale_s;
  PosVel out = lagrangeInterpolate(std::span<const double>(tau.data(), points), std::span(s.r_m).subspan(first, points),
                                   (t_s - centre_s) / scale_s);
  out.velocity_mps /= scale_s;
  return out;
}

std::vector<int> Sp3Table::prns() const {
  std::vector<int> out;
  for (const auto& [name, s] : series_) {
    if (name.size() == 3 && name[0] == options_.system) out.push_back((name[1] - '0') * 10 + (name[2] - '0'));
  }
  return out;
}

std::vector<std::string> Sp3Table::satellites() const {
  std::vector<std::string> out;
  for (const auto& [name, s] : series_) out.push_back(name);
  return out;
}

std::pair<Epoch, Epoch> Sp3Table::span(std::string_view sat) const {
  const Series& s = series(sat);
  return {origin_ + Duration::seconds(s.t_s.front()), origin_ + Duration::seconds(s.t_s.back())};
}

}  // namespace lnss::gnss
