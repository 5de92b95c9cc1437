// almanac.cpp — YUMA/SEM readers and the IS-GPS-200 almanac orbit (see almanac.hpp).
#include "lnss/gnss/almanac.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <optional>

#include "lnss/core/error.hpp"
#include "lnss/core/text.hpp"
#include "lnss/core/units.hpp"
#include "orbit_text.hpp"

namespace lnss::gnss {

namespace {

//! SEM inclinations are offsets from this reference, IS-GPS-200 Table 20-VI note (0.30 semicircles).
constexpr double kSemReferenceInclination_semicircles = 0.30;
constexpr double kMaxSqrtA_sqrtm = 1.0e5;  //!< [m^½] sanity bound (a < 1e10 m)
constexpr int kMaxPrn = 63;

using text::lower;

std::string quoted(std::string_view s) {
  constexpr std::size_t kMaxShown = 40;
  std::string out = "got '" + std::string(s.substr(0, kMaxShown));
  if (s.size() > kMaxShown) out += "...";
  return out + "'";
}

//! Range checks common to both formats, on a complete record.
void validateRecord(const AlmanacRecord& r, const std::string& source, std::size_t line,
                    bool yuma) {
  if (r.prn < 1 || r.prn > kMaxPrn) {
    throw InputError(source, line, yuma ? "ID" : "PRN", "a PRN in 1..63", std::to_string(r.prn));
  }
  if (!(r.eccentricity >= 0.0 && r.eccentricity < 1.0)) {
    throw InputError(source, line, yuma ? "Eccentricity" : "eccentricity", "a number in [0, 1)");
  }
  if (!(r.sqrt_a_sqrtm > 0.0 && r.sqrt_a_sqrtm <= kMaxSqrtA_sqrtm)) {
    throw InputError(source, line, yuma ? "SQRT(A)" : "sqrt(A)", "a number in (0, 1e5] m^1/2");
  }
  if (!(r.toa_s >= 0.0 && r.toa_s <= kSecondsPerGpsWeek_s)) {
    throw InputError(source, line, yuma ? "Time of Applicability" : "TOA",
                     "seconds of week in [0, 604800]");
  }
  if (r.week_mod1024 < 0 || r.week_mod1024 > 100000) {
    throw InputError(source, line, yuma ? "week" : "week", "a GPS week number >= 0");
  }
  if (r.health < 0 || r.config_code < 0 || r.svn < 0 || r.ura_index < 0) {
    throw InputError(source, line, "health/SVN/URA/configuration", "non-negative integers");
  }
}

// ---- YUMA -----------------------------------------------------------------------------------

enum class YumaField {
  Id, Health, Eccentricity, Toa, Inclination, RaanRate, SqrtA, Raan0, ArgPerigee, MeanAnomaly,
  Af0, Af1, Week, Count
};

struct YumaKey {
  std::string_view prefix;  // lower-case prefix of the name before ':'
  YumaField field;
};

constexpr std::array<YumaKey, 13> kYumaKeys{{
    {"id", YumaField::Id},
    {"health", YumaField::Health},
    {"eccentricity", YumaField::Eccentricity},
    {"time of applicability", YumaField::Toa},
    {"orbital inclination", YumaField::Inclination},
    {"rate of right ascen", YumaField::RaanRate},
    {"sqrt(a)", YumaField::SqrtA},
    {"right ascen at", YumaField::Raan0},
    {"argument of perigee", YumaField::ArgPerigee},
    {"mean anom", YumaField::MeanAnomaly},
    {"af0", YumaField::Af0},
    {"af1", YumaField::Af1},
    {"week", YumaField::Week},
}};

constexpr std::array<std::string_view, 13> kYumaNames{
    "ID", "Health", "Eccentricity", "Time of Applicability(s)", "Orbital Inclination(rad)",
    "Rate of Right Ascen(r/s)", "SQRT(A) (m 1/2)", "Right Ascen at Week(rad)",
    "Argument of Perigee(rad)", "Mean Anom(rad)", "Af0(s)", "Af1(s/s)", "week"};

struct YumaBlock {
  std::size_t header_line = 0;
  std::array<std::optional<double>, static_cast<std::size_t>(YumaField::Count)> values{};
  std::array<std::size_t, static_cast<std::size_t>(YumaField::Count)> lines{};
};

AlmanacRecord finishYuma(const YumaBlock& b, const std::string& source,
                         const AlmanacReadOptions& options) {
  for (std::size_t i = 0; i < b.values.size(); ++i) {
    if (!b.values[i]) {
      throw InputError(source, b.header_line, std::string(kYumaNames[i]),
                       "a '" + std::string(kYumaNames[i]) + ":' line in this almanac block",
                       "it is missing");
    }
  }
  auto v = [&](YumaField f) { return *b.values[static_cast<std::size_t>(f)]; };
  auto integer = [&](YumaField f) {
    const double x = v(f);
    if (x != std::floor(x) || std::abs(x) > 1e6) {
      const auto i = static_cast<std::size_t>(f);
      throw InputError(source, b.lines[i], std::string(kYumaNames[i]), "an integer");
    }
    return static_cast<int>(x);
  };
  AlmanacRecord r;
  r.prn = integer(YumaField::Id);
  r.health = integer(YumaField::Health);
  r.eccentricity = v(YumaField::Eccentricity);
  r.toa_s = v(YumaField::Toa);
  r.inclination_rad = v(YumaField::Inclination);
  r.raan_rate_radps = v(YumaField::RaanRate);
  r.sqrt_a_sqrtm = v(YumaField::SqrtA);
  r.raan0_rad = v(YumaField::Raan0);
  r.arg_perigee_rad = v(YumaField::ArgPerigee);
  r.mean_anomaly_rad = v(YumaField::MeanAnomaly);
  r.af0_s = v(YumaField::Af0);
  r.af1_sps = v(YumaField::Af1);
  r.week_mod1024 = integer(YumaField::Week);
  r.source_line = b.header_line;
  validateRecord(r, source, b.header_line, true);
  r.week = resolveGpsWeek(r.week_mod1024, options.week_reference);
  return r;
}

}  // namespace

int resolveGpsWeek(int week_mod1024, const Epoch& reference) {
  if (week_mod1024 >= 1024) return week_mod1024;
  int reference_week = 0;
  double reference_sow_s = 0.0;
  reference.toGpsWeekSeconds(reference_week, reference_sow_s);
  const double k = std::floor((reference_week - week_mod1024) / 1024.0 + 0.5);
  return week_mod1024 + 1024 * std::max(0, static_cast<int>(k));
}

std::vector<AlmanacRecord> parseYuma(std::string_view text, const std::string& source,
                                     const AlmanacReadOptions& options) {
  std::vector<AlmanacRecord> records;
  std::optional<YumaBlock> block;
  for (const auto& [raw, number] : detail::splitLines(text)) {
    const std::string_view line = text::trim(raw);
    if (line.empty()) continue;
    if (line.front() == '*') {  // "******** Week 278 almanac for PRN-02 ********"
      if (block) records.push_back(finishYuma(*block, source, options));
      if (lower(line).find("almanac") == std::string::npos) {
        throw InputError(source, number, "block header",
                         "'******** Week N almanac for PRN-xx ********'", quoted(line));
      }
      block = YumaBlock{};
      block->header_line = number;
      continue;
    }
    if (!block) {
      throw InputError(source, number, "block header",
                       "'******** Week N almanac for PRN-xx ********' before any field",
                       quoted(line));
    }
    const std::size_t colon = line.find(':');
    if (colon == std::string_view::npos) {
      throw InputError(source, number, "field", "a 'Name: value' line", quoted(line));
    }
    const std::string name = lower(text::trim(line.substr(0, colon)));
    const YumaKey* key = nullptr;
    for (const YumaKey& k : kYumaKeys) {
      if (name.starts_with(k.prefix)) {
        key = &k;
        break;
      }
    }
    if (key == nullptr) {
      throw InputError(source, number, std::string(text::trim(line.substr(0, colon))),
                       "a YUMA field name (ID, Health, Eccentricity, ...)");
    }
    const auto index = static_cast<std::size_t>(key->field);
    const std::string field_name(kYumaNames[index]);
    if (block->values[index]) {
      throw InputError(source, number, field_name, "one value per almanac block",
                       "it appears twice");
    }
    const std::string_view value_text = line.substr(colon + 1);
    const std::optional<double> value = detail::parseDouble(value_text);
    if (!value) throw InputError(source, number, field_name, "a number", quoted(value_text));
    block->values[index] = value;
    block->lines[index] = number;
  }
  if (block) records.push_back(finishYuma(*block, source, options));
  if (records.empty()) {
    throw InputError(source, 0, "almanac block", "at least one YUMA almanac block",
                     "the file has none");
  }
  if (options.healthy_only) std::erase_if(records, [](const auto& r) { return !r.healthy(); });
  return records;
}

std::vector<AlmanacRecord> readYuma(const std::string& path, const AlmanacReadOptions& options) {
  return parseYuma(detail::readWholeFile(path), path, options);
}

// ---- SEM ------------------------------------------------------------------------------------

std::vector<AlmanacRecord> parseSem(std::string_view text, const std::string& source,
                                    const AlmanacReadOptions& options) {
  struct Token {
    std::string_view text;
    std::size_t line;
  };
  const auto lines = detail::splitLines(text);
  std::size_t first = 0;  // index of line 1 (skip leading blank lines)
  while (first < lines.size() && text::trim(lines[first].text).empty()) ++first;
  if (first >= lines.size()) {
    throw InputError(source, 0, "record count", "'<count> <title>' on the first line",
                     "the file is empty");
  }
  // Line 1: "<count> <title>"; the title may hold blanks, so only its first word is read.
  const std::string_view line1 = text::trim(lines[first].text);
  const std::string_view count_text = line1.substr(0, line1.find_first_of(" \t"));
  const std::optional<int> count = detail::parseInt(count_text);
  if (!count || *count < 1 || *count > 1024) {
    throw InputError(source, lines[first].number, "record count", "an integer in 1..1024",
                     quoted(count_text));
  }
  std::vector<Token> tokens;
  for (std::size_t i = first + 1; i < lines.size(); ++i) {
    std::string_view rest = lines[i].text;
    for (;;) {
      const std::size_t b = rest.find_first_not_of(" \t\r\v\f");
      if (b == std::string_view::npos) break;
      rest.remove_prefix(b);
      const std::size_t e = std::min(rest.find_first_of(" \t\r\v\f"), rest.size());
      tokens.push_back({rest.substr(0, e), lines[i].number});
      rest.remove_prefix(e);
    }
  }
  std::size_t next = 0;
  const std::size_t last_line = lines.back().number;
  auto number = [&](const char* field) -> std::pair<double, std::size_t> {
    if (next >= tokens.size()) {
      throw InputError(source, last_line, field, "a number", "the file ends early (truncated?)");
    }
    const Token& t = tokens[next++];
    const std::optional<double> v = detail::parseDouble(t.text);
    if (!v) throw InputError(source, t.line, field, "a number", quoted(t.text));
    return {*v, t.line};
  };
  auto integer = [&](const char* field) -> std::pair<int, std::size_t> {
    if (next >= tokens.size()) {
      throw InputError(source, last_line, field, "an integer", "the file ends early (truncated?)");
    }
    const Token& t = tokens[next++];
    const std::optional<int> v = detail::parseInt(t.text);
    if (!v) throw InputError(source, t.line, field, "an integer", quoted(t.text));
    return {*v, t.line};
  };
  const int week_mod1024 = integer("week").first;
  const double toa_s = number("TOA").first;
  const double semicircle = units::kSemicircle;
  std::vector<AlmanacRecord> records;
  records.reserve(static_cast<std::size_t>(*count));
  for (int k = 0; k < *count; ++k) {
    AlmanacRecord r;
    std::size_t line = 0;
    std::tie(r.prn, line) = integer("PRN");
    r.source_line = line;
    r.svn = integer("SVN").first;
    r.ura_index = integer("URA index").first;
    r.eccentricity = number("eccentricity").first;
    const double di_semicircles = number("inclination offset").first;
    r.inclination_rad = (kSemReferenceInclination_semicircles + di_semicircles) * semicircle;
    r.raan_rate_radps = number("rate of right ascension").first * semicircle;
    r.sqrt_a_sqrtm = number("sqrt(A)").first;
    r.raan0_rad = number("right ascension at week").first * semicircle;
    r.arg_perigee_rad = number("argument of perigee").first * semicircle;
    r.mean_anomaly_rad = number("mean anomaly").first * semicircle;
    r.af0_s = number("af0").first;
    r.af1_sps = number("af1").first;
    r.health = integer("health").first;
    r.config_code = integer("configuration").first;
    r.toa_s = toa_s;
    r.week_mod1024 = week_mod1024;
    validateRecord(r, source, line, false);
    r.week = resolveGpsWeek(r.week_mod1024, options.week_reference);
    records.push_back(r);
  }
  if (next < tokens.size()) {
    throw InputError(source, tokens[next].line, "end of file",
                     "no data after the " + std::to_string(*count) + " records the first line declares",
                     quoted(tokens[next].text));
  }
  if (options.healthy_only) std::erase_if(records, [](const auto& r) { return !r.healthy(); });
  return records;
}

std::vector<AlmanacRecord> readSem(const std::string& path, const AlmanacReadOptions& options) {
  return parseSem(detail::readWholeFile(path), path, options);
}

std::vector<AlmanacRecord> readAlmanac(const std::string& path, AlmanacFormat format,
                                       const AlmanacReadOptions& options) {
  return format == AlmanacFormat::Yuma ? readYuma(path, options) : readSem(path, options);
}

// ---- orbit ----------------------------------------------------------------------------------

GpsOrbitElements almanacOrbitElements(const AlmanacRecord& r) {
  // IS-GPS-200 §20.3.3.5.2.1: the almanac is evaluated with the Table 20-IV algorithm, with
  // toa for toe and every parameter the almanac does not carry (Δn, IDOT, Cxx) set to zero.
  GpsOrbitElements el;
  el.toe_week = r.week;
  el.toe_s = r.toa_s;
  el.sqrt_a_sqrtm = r.sqrt_a_sqrtm;
  el.eccentricity = r.eccentricity;
  el.inclination_rad = r.inclination_rad;
  el.raan0_rad = r.raan0_rad;
  el.raan_rate_radps = r.raan_rate_radps;
  el.arg_perigee_rad = r.arg_perigee_rad;
  el.mean_anomaly_rad = r.mean_anomaly_rad;
  return el;
}

PosVel almanacStateEcef(const AlmanacRecord& record, const Epoch& t) {
  return evaluateGpsOrbit(almanacOrbitElements(record), t).ecef;
}

double almanacClockOffset_s(const AlmanacRecord& record, const Epoch& t) {
  // IS-GPS-200 §20.3.3.5.2.3: Δtsv = af0 + af1 tk, tk from toa.
  return record.af0_s + record.af1_sps * (t - record.toa()).toSeconds();
}

AlmanacConstellation::AlmanacConstellation(std::vector<AlmanacRecord> records,
                                           AlmanacConstellationOptions options) {
  if (options.healthy_only) std::erase_if(records, [](const auto& r) { return !r.healthy(); });
  // Stable sort + keep the last of equal PRNs: "a later duplicate wins".
  std::stable_sort(records.begin(), records.end(),
                   [](const auto& a, const auto& b) { return a.prn < b.prn; });
  for (auto& r : records) {
    if (!records_.empty() && records_.back().prn == r.prn) {
      records_.back() = r;
    } else {
      records_.push_back(r);
    }
  }
}

const AlmanacRecord& AlmanacConstellation::record(int prn) const {
  const auto it = std::lower_bound(records_.begin(), records_.end(), prn,
                                   [](const AlmanacRecord& r, int p) { return r.prn < p; });
  if (it == records_.end() || it->prn != prn) {
    throw CoverageError("GPS almanac", "PRN " + std::to_string(prn), "no record for this PRN");
  }
  return *it;
}

PosVel AlmanacConstellation::stateEcef(int prn, const Epoch& t) const {
  return almanacStateEcef(record(prn), t);
}

std::vector<int> AlmanacConstellation::prns() const {
  std::vector<int> out;
  out.reserve(records_.size());
  for (const auto& r : records_) out.push_back(r.prn);
  return out;
}

}  // namespace lnss::gnss
