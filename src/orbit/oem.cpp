// CCSDS 502.0-B-2 Orbit Ephemeris Message (KVN) reader and writer (see oem.hpp).
#include "lnss/orbit/oem.hpp"
#include "lnss/core/read_file.hpp"

#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <system_error>

#include "lnss/core/atomic_file.hpp"
#include "lnss/core/error.hpp"
#include "lnss/core/text.hpp"
#include "lnss/core/units.hpp"
#include "lnss/frames/frames.hpp"
#include "lnss/time/time_scales.hpp"
#include "oem_internal.hpp"

namespace lnss::orbit {

namespace {

// ---- text helpers ---------------------------------------------------------------------

using text::trim;
using text::upper;

std::string gotText(std::string_view s) {
  constexpr std::size_t kMax = 60;
  std::string out = "got '";
  out.append(s.substr(0, kMax));
  if (s.size() > kMax) out += "...";
  return out + "'";
}

// ---- the value sets of 502.0-B-2 Annex A that lnss supports --------------------------

enum class Centre { Earth, Moon, SolarSystemBarycentre, EarthMoonBarycentre };
// Icrs: ICRF/GCRF axes; Eme2000, Mod, Tod: the classical equator-equinox axes, rotated to ICRS
// axes by trajectory() (frames.hpp gcrsToEme2000 / gcrsToMeanOfDate / gcrsToTrueOfDate).
enum class Axes { Icrs, Eme2000, Mod, Tod, Itrf, Teme, MoonPa, MoonMe };

constexpr const char* kCentreExpected =
    "one of EARTH, MOON (or LUNA), SOLAR SYSTEM BARYCENTER, EARTH-MOON BARYCENTER";
constexpr const char* kFrameExpected =
    "one of ICRF, GCRF, EME2000, MOD, TOD, ITRF-93, ITRF-97, ITRF2000, ITRFyyyy, TEME, MOON_PA, MOON_ME";
constexpr const char* kTimeExpected =
    "one of UTC, TAI, TT, TDB, GPS, TCG, TCB (CCSDS 502.0-B Annex A; UT1 needs the Earth's UT1-UTC, which an OEM does not carry)";

std::optional<Centre> centreOf(std::string_view name) {
  const std::string u = upper(name);
  if (u == "EARTH") return Centre::Earth;
  if (u == "MOON" || u == "LUNA") return Centre::Moon;  // LUNA: GMAT's name for the Moon
  if (u == "SOLAR SYSTEM BARYCENTER") return Centre::SolarSystemBarycentre;
  if (u == "EARTH-MOON BARYCENTER" || u == "EARTH BARYCENTER") return Centre::EarthMoonBarycentre;
  return std::nullopt;
}

std::optional<Axes> axesOf(std::string_view name) {
  const std::string u = upper(name);
  if (u == "ICRF" || u == "GCRF") return Axes::Icrs;
  if (u == "EME2000") return Axes::Eme2000;
  if (u == "MOD") return Axes::Mod;
  if (u == "TOD") return Axes::Tod;
  if (u == "ITRF-93" || u == "ITRF-97" || u == "ITRF2000") return Axes::Itrf;
  if (u.size() == 8 && u.rfind("ITRF", 0) == 0 &&
      std::all_of(u.begin() + 4, u.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    return Axes::Itrf;
  }
  if (u == "TEME") return Axes::Teme;
  if (u == "MOON_PA") return Axes::MoonPa;
  if (u == "MOON_ME") return Axes::MoonMe;
  return std::nullopt;
}

struct TimeSystem {
  TimeScale scale;        //!< the scale the epoch text is read in (TT for TCG, TDB for TCB)
  CoordinateTime coordinate;
};

std::optional<TimeSystem> timeSystemOf(std::string_view name) {
  const std::string u = upper(name);
  if (u == "UTC") return TimeSystem{TimeScale::UTC, CoordinateTime::None};
  if (u == "TAI") return TimeSystem{TimeScale::TAI, CoordinateTime::None};
  if (u == "TT") return TimeSystem{TimeScale::TT, CoordinateTime::None};
  if (u == "TDB") return TimeSystem{TimeScale::TDB, CoordinateTime::None};
  if (u == "GPS") return TimeSystem{TimeScale::GPST, CoordinateTime::None};
  if (u == "TCG") return TimeSystem{TimeScale::TT, CoordinateTime::TCG};
  if (u == "TCB") return TimeSystem{TimeScale::TDB, CoordinateTime::TCB};
  return std::nullopt;
}

/*! The instant of a file epoch: the text is read in `scale`; for TCG and TCB that reading is the
 *  coordinate time's (IAU 2000 B1.9, IAU 2006 B3: lnss/time/time_scales.hpp). */
Epoch fromFileTime(const Epoch& read, CoordinateTime c) {
  switch (c) {
    case CoordinateTime::None: return read;
    case CoordinateTime::TCG: return timescales::fromTcgJd2(read.toJd2(TimeScale::TT));
    case CoordinateTime::TCB: return timescales::fromTcbJd2(read.toJd2(TimeScale::TDB));
  }
  return read;
}
//! The inverse: the Epoch whose reading in the base scale is the coordinate time of `t`.
Epoch toFileTime(const Epoch& t, CoordinateTime c) {
  switch (c) {
    case CoordinateTime::None: return t;
    case CoordinateTime::TCG: { const Jd2 j = timescales::toTcgJd2(t); return Epoch::fromJd2(j.jd1, j.jd2, TimeScale::TT); }
    case CoordinateTime::TCB: { const Jd2 j = timescales::toTcbJd2(t); return Epoch::fromJd2(j.jd1, j.jd2, TimeScale::TDB); }
  }
  return t;
}

const char* timeSystemName(TimeScale s, CoordinateTime c = CoordinateTime::None) {
  if (c == CoordinateTime::TCG) return "TCG";
  if (c == CoordinateTime::TCB) return "TCB";
  switch (s) {
    case TimeScale::UTC: return "UTC";
    case TimeScale::TAI: return "TAI";
    case TimeScale::TT: return "TT";
    case TimeScale::TDB: return "TDB";
    case TimeScale::GPST: return "GPS";
  }
  return "UTC";
}

// ---- numbers and epochs ---------------------------------------------------------------

/*! A KVN real in file units (502.0-B-2 §7.5: optional sign, decimal or exponent notation)
 *  converted to SI by shifting its decimal exponent by `si_exponent` (3 for km -> m, 6 for
 *  km^2 -> m^2): the SI double is the correctly rounded value of the exact decimal number, so no
 *  second rounding happens (a multiplication by 1000 would round twice, and could not reproduce
 *  ~2 % of all doubles on the way back). Must be finite. */
double parseSi(std::string_view tok, int si_exponent, const std::string& file, std::size_t line,
               const char* field) {
  std::string_view t = tok;
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  const auto bad = [&]() -> double { throw InputError(file, line, field, "a finite number", gotText(tok)); };
  if (t.empty() || !(std::isdigit(static_cast<unsigned char>(t.front())) || t.front() == '-' ||
                     t.front() == '.')) {
    return bad();
  }
  const std::size_t epos = t.find_first_of("eE");
  const std::string_view mantissa = t.substr(0, epos);
  long long exponent = 0;
  if (epos != std::string_view::npos) {
    std::string_view e = t.substr(epos + 1);
    if (!e.empty() && e.front() == '+') e.remove_prefix(1);
    const auto [p, ec] = std::from_chars(e.data(), e.data() + e.size(), exponent);
    if (e.empty() || ec != std::errc() || p != e.data() + e.size() || exponent > 100000 ||
        exponent < -100000) {
      return bad();
    }
  }
  const std::string shifted = std::string(mantissa) + "e" + std::to_string(exponent + si_exponent);
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(shifted.data(), shifted.data() + shifted.size(), v);
  if (ec != std::errc() || ptr != shifted.data() + shifted.size() || !std::isfinite(v) ||
      mantissa.find_first_of("eE") != std::string_view::npos) {
    return bad();
  }
  return v;
}

/*! The text, in file units, of an SI value: its shortest round-trip decimal (std::to_chars,
 *  <= 17 significant digits) with the decimal exponent lowered by `si_exponent`. parseSi of that
 *  text gives back `value_si` bit for bit. */
std::string siToText(double value_si, int si_exponent) {
  char buf[48];
  const auto res = std::to_chars(buf, buf + sizeof buf, value_si, std::chars_format::scientific);
  const std::string s(buf, res.ptr);
  const std::size_t epos = s.find('e');
  const int exponent = std::stoi(s.substr(epos + 1)) - si_exponent;
  char exp_text[16];
  std::snprintf(exp_text, sizeof exp_text, "E%+03d", exponent);
  return s.substr(0, epos) + exp_text;
}

constexpr int kKmToM = 3;    // km -> m, km/s -> m/s, km/s^2 -> m/s^2
static_assert(units::kKilometre == 1e3, "the decimal shifts below are units::kKilometre");
constexpr int kKm2ToM2 = 6;  // km^2 -> m^2 (and /s, /s^2)

/*! A CCSDS epoch "YYYY-MM-DDThh:mm:ss[.d..][Z]" or "YYYY-DDDThh:mm:ss[.d..][Z]"
 *  (502.0-B-2 §7.5.10) in `scale`. */
Epoch parseCcsdsEpoch(std::string_view text, TimeScale scale, const std::string& file,
                      std::size_t line, const char* field) {
  constexpr const char* kExpected =
      "a CCSDS epoch YYYY-MM-DDThh:mm:ss[.d] or YYYY-DDDThh:mm:ss[.d] (502.0-B-2 §7.5.10)";
  std::string_view t = text;
  if (!t.empty() && t.back() == 'Z') t.remove_suffix(1);
  const std::size_t tpos = t.find('T');
  const bool shape_ok =
      (tpos == 8 || tpos == 10) && t.size() >= tpos + 9 && t[tpos + 3] == ':' &&
      t[tpos + 6] == ':' &&
      std::all_of(t.begin(), t.end(), [](char c) {
        return (c >= '0' && c <= '9') || c == '-' || c == 'T' || c == ':' || c == '.';
      });
  if (!shape_ok) throw InputError(file, line, field, kExpected, gotText(text));
  try {
    return Epoch::parse(t, scale);
  } catch (const InputError& e) {
    throw InputError(file, line, field, kExpected, e.field() + ": " + e.expected());
  }
}

// ---- the line classifier ------------------------------------------------------------

enum class Kind { Comment, MetaStart, MetaStop, CovStart, CovStop, KeyValue, Raw };

struct Line {
  std::size_t number;
  Kind kind;
  std::string_view text;   //!< whole trimmed line
  std::string_view key;    //!< KeyValue: keyword
  std::string_view value;  //!< KeyValue: value; Comment: the comment text
};

Line classify(std::size_t number, std::string_view raw) {
  Line l{number, Kind::Raw, trim(raw), {}, {}};
  const std::string_view t = l.text;
  if (t.rfind("COMMENT", 0) == 0 &&
      (t.size() == 7 || text::isBlank(t[7]))) {
    l.kind = Kind::Comment;
    l.value = trim(t.substr(7));
  } else if (t == "META_START") {
    l.kind = Kind::MetaStart;
  } else if (t == "META_STOP") {
    l.kind = Kind::MetaStop;
  } else if (t == "COVARIANCE_START") {
    l.kind = Kind::CovStart;
  } else if (t == "COVARIANCE_STOP") {
    l.kind = Kind::CovStop;
  } else if (const auto eq = t.find('='); eq != std::string_view::npos) {
    l.kind = Kind::KeyValue;
    l.key = trim(t.substr(0, eq));
    l.value = trim(t.substr(eq + 1));
  }
  return l;
}

// ---- the parser ---------------------------------------------------------------------

constexpr std::array<const char*, 14> kMetadataKeys = {
    "OBJECT_NAME", "OBJECT_ID", "CENTER_NAME", "REF_FRAME", "REF_FRAME_EPOCH", "TIME_SYSTEM",
    "START_TIME", "USEABLE_START_TIME", "USEABLE_STOP_TIME", "STOP_TIME", "INTERPOLATION",
    "INTERPOLATION_DEGREE", "", ""};
constexpr std::array<const char*, 7> kMandatoryMetadata = {
    "OBJECT_NAME", "OBJECT_ID", "CENTER_NAME", "REF_FRAME", "TIME_SYSTEM", "START_TIME", "STOP_TIME"};
constexpr std::array<const char*, 9> kDataFields = {"X",      "Y",      "Z",      "X_DOT", "Y_DOT",
                                                    "Z_DOT",  "X_DDOT", "Y_DDOT", "Z_DDOT"};

bool isMetadataKey(std::string_view key) {
  return std::any_of(kMetadataKeys.begin(), kMetadataKeys.end(),
                     [&](const char* k) { return *k != '\0' && key == k; });
}

struct RawValue {
  std::string value;
  std::size_t line;
};

class Parser {
 public:
  //! `reported_lines` (the XML form): the source line to name for each text line (1-based).
  Parser(std::string_view text, const std::string& source, const std::vector<std::size_t>* reported_lines = nullptr)
      : source_(source) {
    std::size_t number = 0, pos = 0;
    auto report = [&](std::size_t n) { return reported_lines && n <= reported_lines->size() ? (*reported_lines)[n - 1] : n; };
    while (pos <= text.size()) {
      const std::size_t nl = text.find('\n', pos);
      const std::string_view raw =
          text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
      ++number;
      Line l = classify(report(number), raw);
      if (!l.text.empty()) lines_.push_back(l);
      if (nl == std::string_view::npos) break;
      pos = nl + 1;
    }
    last_line_ = lines_.empty() ? report(number) : lines_.back().number;  // "end of file" = last non-blank line
  }

  OemFile run() {
    OemFile file;
    std::size_t i = parseHeader(file.header);
    while (i < lines_.size()) {
      // lines_[i] is META_START here.
      OemSegment seg;
      seg.source = source_;
      seg.meta_start_line = lines_[i].number;
      i = parseMetadata(i + 1, seg);
      i = parseData(i, seg);
      if (i < lines_.size() && lines_[i].kind == Kind::CovStart) {
        i = parseCovariance(i, seg);
        if (i < lines_.size() && lines_[i].kind != Kind::MetaStart) {
          fail(lines_[i], "COVARIANCE_STOP", "META_START or the end of the file after COVARIANCE_STOP",
               gotText(lines_[i].text));
        }
      }
      file.segments.push_back(std::move(seg));
    }
    return file;
  }

 private:
  [[noreturn]] void fail(const Line& l, std::string_view field, std::string_view expected,
                         std::string detail = {}) const {
    throw InputError(source_, l.number, std::string(field), std::string(expected), std::move(detail));
  }

  // 502.0-B-2 §5.2.2, Table 5-2: CCSDS_OEM_VERS first, COMMENTs, CREATION_DATE, ORIGINATOR.
  std::size_t parseHeader(OemHeader& h) {
    if (lines_.empty()) {
      throw InputError(source_, 1, "CCSDS_OEM_VERS", "an OEM starting 'CCSDS_OEM_VERS = 2.0'",
                       "the file is empty");
    }
    const Line& first = lines_.front();
    if (first.kind != Kind::KeyValue || first.key != "CCSDS_OEM_VERS") {
      fail(first, "CCSDS_OEM_VERS", "'CCSDS_OEM_VERS = 2.0' as the first line (502.0-B-2 §5.2.2)",
           gotText(first.text));
    }
    if (first.value != "3.0" && first.value != "2.0" && first.value != "1.0") {
      fail(first, "CCSDS_OEM_VERS", "version 3.0 or 2.0 (or 1.0)", gotText(first.value));
    }
    h.version = std::string(first.value);
    const bool v3 = h.version == "3.0";
    std::optional<std::size_t> classification_line, message_id_line;
    std::optional<std::size_t> creation_line, originator_line;
    std::size_t i = 1;
    for (; i < lines_.size(); ++i) {
      const Line& l = lines_[i];
      if (l.kind == Kind::MetaStart) break;
      if (l.kind == Kind::Comment) {
        if (creation_line || originator_line) {
          fail(l, "COMMENT", "comments only at the start of the header (502.0-B-2 §7.8)");
        }
        h.comments.emplace_back(l.value);
      } else if (l.kind == Kind::KeyValue && (l.key == "CREATION_DATE" || l.key == "ORIGINATOR")) {
        auto& seen = l.key == "CREATION_DATE" ? creation_line : originator_line;
        if (seen) fail(l, l.key, "the keyword once", "already on line " + std::to_string(*seen));
        if (l.value.empty()) fail(l, l.key, "a value");
        seen = l.number;
        if (l.key == "CREATION_DATE") {
          h.creation_date = parseCcsdsEpoch(l.value, TimeScale::UTC, source_, l.number, "CREATION_DATE");
        } else {
          h.originator = std::string(l.value);
        }
      } else if (l.kind == Kind::KeyValue && (l.key == "CLASSIFICATION" || l.key == "MESSAGE_ID")) {
        // 502.0-B-3 Table 5-2: optional header keywords of version 3.0.
        if (!v3) fail(l, l.key, "a version 2.0 header keyword (CCSDS_OEM_VERS = 3.0 has " + std::string(l.key) + ")");
        auto& seen = l.key == "CLASSIFICATION" ? classification_line : message_id_line;
        if (seen) fail(l, l.key, "the keyword once", "already on line " + std::to_string(*seen));
        if (l.value.empty()) fail(l, l.key, "a value");
        seen = l.number;
        (l.key == "CLASSIFICATION" ? h.classification : h.message_id) = std::string(l.value);
      } else if (l.kind == Kind::KeyValue) {
        fail(l, l.key,
             v3 ? "a header keyword (CREATION_DATE, ORIGINATOR, CLASSIFICATION, MESSAGE_ID, COMMENT; 502.0-B-3 Table 5-2)"
                : "a header keyword (CREATION_DATE, ORIGINATOR, COMMENT; 502.0-B-2 Table 5-2)",
             "unknown keyword here");
      } else {
        fail(l, "header", "a header line or META_START", gotText(l.text));
      }
    }
    const Line& at = i < lines_.size() ? lines_[i] : lines_.back();
    if (!creation_line) fail(at, "CREATION_DATE", "the mandatory header keyword (Table 5-2)", "missing");
    if (!originator_line) fail(at, "ORIGINATOR", "the mandatory header keyword (Table 5-2)", "missing");
    if (i >= lines_.size()) {
      throw InputError(source_, last_line_, "META_START", "at least one segment (META_START)",
                       "the file ends after the header");
    }
    return i;
  }

  // 502.0-B-2 §5.2.3, Table 5-3. Returns the index after META_STOP.
  std::size_t parseMetadata(std::size_t i, OemSegment& seg) {
    const std::size_t start_line = seg.meta_start_line;
    std::map<std::string, RawValue, std::less<>> kv;
    bool keywords_seen = false;
    for (; i < lines_.size(); ++i) {
      const Line& l = lines_[i];
      if (l.kind == Kind::MetaStop) break;
      if (l.kind == Kind::Comment) {
        if (keywords_seen) fail(l, "COMMENT", "comments only at the start of the metadata (§7.8)");
        seg.metadata.comments.emplace_back(l.value);
      } else if (l.kind == Kind::KeyValue && l.key.rfind("USER_DEFINED_", 0) == 0 && l.key.size() > 13) {
        // User-defined parameters (502.0-B-3 §7.5.2 style), kept in order and written back.
        for (const auto& [k, v] : seg.metadata.user_defined) {
          if (k == l.key) fail(l, l.key, "the keyword once");
        }
        seg.metadata.user_defined.emplace_back(std::string(l.key), std::string(l.value));
        keywords_seen = true;
      } else if (l.kind == Kind::KeyValue) {
        if (!isMetadataKey(l.key)) {
          fail(l, l.key, "an OEM metadata keyword (502.0-B-2/B-3 Table 5-3, or USER_DEFINED_*)", "unknown keyword");
        }
        if (const auto it = kv.find(l.key); it != kv.end()) {
          fail(l, l.key, "the keyword once", "already on line " + std::to_string(it->second.line));
        }
        if (l.value.empty()) fail(l, l.key, "a value");
        kv.emplace(std::string(l.key), RawValue{std::string(l.value), l.number});
        keywords_seen = true;
      } else {
        fail(l, "META_STOP", "META_STOP closing the META_START of line " + std::to_string(start_line),
             gotText(l.text));
      }
    }
    if (i >= lines_.size()) {
      throw InputError(source_, last_line_, "META_STOP",
                       "META_STOP closing the META_START of line " + std::to_string(start_line),
                       "end of file reached");
    }
    const Line& stop = lines_[i];
    for (const char* key : kMandatoryMetadata) {
      if (kv.find(key) == kv.end()) {
        fail(stop, key, "the mandatory metadata keyword (502.0-B-2 Table 5-3)",
             "missing in the metadata started on line " + std::to_string(start_line));
      }
    }
    OemMetadata& m = seg.metadata;
    m.object_name = kv.at("OBJECT_NAME").value;
    m.object_id = kv.at("OBJECT_ID").value;
    const RawValue& centre = kv.at("CENTER_NAME");
    if (!centreOf(centre.value)) {
      throw InputError(source_, centre.line, "CENTER_NAME", kCentreExpected, gotText(centre.value));
    }
    m.center_name = centre.value;
    const RawValue& frame = kv.at("REF_FRAME");
    if (!axesOf(frame.value)) {
      throw InputError(source_, frame.line, "REF_FRAME", kFrameExpected, gotText(frame.value));
    }
    m.ref_frame = frame.value;
    const RawValue& ts = kv.at("TIME_SYSTEM");
    const auto scale = timeSystemOf(ts.value);
    if (!scale) throw InputError(source_, ts.line, "TIME_SYSTEM", kTimeExpected, gotText(ts.value));
    m.time_system = scale->scale;
    m.coordinate_time = scale->coordinate;
    auto epoch = [&](const char* key) -> std::optional<Epoch> {
      const auto it = kv.find(key);
      if (it == kv.end()) return std::nullopt;
      return fromFileTime(parseCcsdsEpoch(it->second.value, m.time_system, source_, it->second.line, key), m.coordinate_time);
    };
    m.start_time = *epoch("START_TIME");
    m.stop_time = *epoch("STOP_TIME");
    m.ref_frame_epoch = epoch("REF_FRAME_EPOCH");
    m.useable_start_time = epoch("USEABLE_START_TIME");
    m.useable_stop_time = epoch("USEABLE_STOP_TIME");
    if (m.stop_time < m.start_time) {
      throw InputError(source_, kv.at("STOP_TIME").line, "STOP_TIME", "STOP_TIME not before START_TIME");
    }
    for (const char* key : {"USEABLE_START_TIME", "USEABLE_STOP_TIME"}) {
      const auto& t = std::string_view(key) == "USEABLE_START_TIME" ? m.useable_start_time
                                                                     : m.useable_stop_time;
      if (t && (*t < m.start_time || *t > m.stop_time)) {
        throw InputError(source_, kv.at(key).line, key, "an epoch within [START_TIME, STOP_TIME]");
      }
    }
    if (m.useable_start_time && m.useable_stop_time && *m.useable_stop_time < *m.useable_start_time) {
      throw InputError(source_, kv.at("USEABLE_STOP_TIME").line, "USEABLE_STOP_TIME",
                       "USEABLE_STOP_TIME not before USEABLE_START_TIME");
    }
    if (const auto it = kv.find("INTERPOLATION"); it != kv.end()) {
      const std::string u = upper(it->second.value);
      if (u != "HERMITE" && u != "LAGRANGE" && u != "LINEAR") {
        throw InputError(source_, it->second.line, "INTERPOLATION", "HERMITE, LAGRANGE or LINEAR",
                         gotText(it->second.value));
      }
      m.interpolation = it->second.value;
    }
    if (const auto it = kv.find("INTERPOLATION_DEGREE"); it != kv.end()) {
      const std::string& v = it->second.value;
      int d = 0;
      const auto [ptr, ec] = std::from_chars(v.data(), v.data() + v.size(), d);
      if (ec != std::errc() || ptr != v.data() + v.size() || d < 1 || d > 32) {
        throw InputError(source_, it->second.line, "INTERPOLATION_DEGREE", "an integer in 1..32",
                         gotText(v));
      }
      m.interpolation_degree = d;
    }
    return i + 1;
  }

  // 502.0-B-2 §5.2.4: ephemeris data lines. Returns the index of the line that ends the data.
  std::size_t parseData(std::size_t i, OemSegment& seg) {
    const OemMetadata& m = seg.metadata;
    // Each line carries its accelerations or not (the 502.0-B-3 example mixes them).
    for (; i < lines_.size(); ++i) {
      const Line& l = lines_[i];
      if (l.kind == Kind::MetaStart || l.kind == Kind::CovStart) break;
      if (l.kind == Kind::Comment) {
        if (!seg.lines.empty()) {
          fail(l, "COMMENT", "comments only at the start of the ephemeris data (502.0-B-2 §7.8)");
        }
        seg.data_comments.emplace_back(l.value);
        continue;
      }
      if (l.kind == Kind::KeyValue) {
        fail(l, l.key, "an ephemeris data line, META_START or COVARIANCE_START",
             "keyword not allowed in the data section");
      }
      if (l.kind != Kind::Raw) {
        fail(l, "ephemeris data", "an ephemeris data line, META_START or COVARIANCE_START",
             gotText(l.text));
      }
      const auto tok = text::words(l.text);
      if (tok.size() != 7 && tok.size() != 10) {
        fail(l, "ephemeris data line",
             "an epoch and 6 numbers (X Y Z X_DOT Y_DOT Z_DOT), or 9 with accelerations",
             "got " + std::to_string(tok.size()) + " columns");
      }
      OemDataLine d;
      d.epoch = fromFileTime(parseCcsdsEpoch(tok[0], m.time_system, source_, l.number, "EPOCH"), m.coordinate_time);
      double v[9];
      for (std::size_t c = 1; c < tok.size(); ++c) {
        v[c - 1] = parseSi(tok[c], kKmToM, source_, l.number, kDataFields[c - 1]);
      }
      d.pv.position_m = {v[0], v[1], v[2]};
      d.pv.velocity_mps = {v[3], v[4], v[5]};
      if (tok.size() == 10) d.acceleration_mps2 = Eigen::Vector3d(v[6], v[7], v[8]);
      if (!seg.lines.empty() && !(seg.lines.back().epoch < d.epoch)) {
        fail(l, "EPOCH", "epochs strictly increasing within a segment (502.0-B-2 §5.2.4)",
             gotText(tok[0]));
      }
      if (d.epoch < m.start_time || d.epoch > m.stop_time) {
        fail(l, "EPOCH", "an epoch within [START_TIME, STOP_TIME] of the segment", gotText(tok[0]));
      }
      seg.lines.push_back(std::move(d));
    }
    if (seg.lines.empty()) {
      const std::size_t where = i < lines_.size() ? lines_[i].number : last_line_;
      throw InputError(source_, where, "ephemeris data line",
                       "at least one data line after the META_STOP of the segment started on line " +
                           std::to_string(seg.meta_start_line));
    }
    return i;
  }

  // 502.0-B-2 §5.2.5, Table 5-4: COVARIANCE_START, then per matrix [COMMENT] EPOCH
  // [COV_REF_FRAME] and 6 rows of the lower triangle (1..6 values), COVARIANCE_STOP.
  std::size_t parseCovariance(std::size_t i, OemSegment& seg) {
    const std::size_t start_line = lines_[i].number;
    ++i;
    std::optional<OemCovariance> cur;
    int row = 0;
    std::vector<std::string> pending_comments;
    auto finish = [&](const Line& l) {
      if (cur) {
        if (row != 6) {
          fail(l, "covariance", "6 rows of the lower-triangular covariance (502.0-B-2 §5.2.5)",
               "got " + std::to_string(row) + " rows");
        }
        seg.covariances.push_back(std::move(*cur));
        cur.reset();
      }
    };
    for (; i < lines_.size(); ++i) {
      const Line& l = lines_[i];
      if (l.kind == Kind::CovStop) {
        finish(l);
        if (!pending_comments.empty()) fail(l, "COMMENT", "a covariance EPOCH after the comments");
        if (seg.covariances.empty()) fail(l, "EPOCH", "at least one covariance matrix");
        return i + 1;
      }
      if (l.kind == Kind::Comment) {
        if (cur && row != 6) fail(l, "COMMENT", "covariance rows, not a comment, inside a matrix");
        finish(l);
        pending_comments.emplace_back(l.value);
      } else if (l.kind == Kind::KeyValue && l.key == "EPOCH") {
        finish(l);
        cur.emplace();
        cur->comments = std::move(pending_comments);
        pending_comments.clear();
        cur->epoch = fromFileTime(parseCcsdsEpoch(l.value, seg.metadata.time_system, source_, l.number, "EPOCH"),
                                  seg.metadata.coordinate_time);
        row = 0;
      } else if (l.kind == Kind::KeyValue && l.key == "COV_REF_FRAME") {
        if (!cur || row != 0 || cur->cov_ref_frame) {
          fail(l, "COV_REF_FRAME", "COV_REF_FRAME once, right after the covariance EPOCH");
        }
        if (l.value.empty()) fail(l, "COV_REF_FRAME", "a value");
        cur->cov_ref_frame = std::string(l.value);
      } else if (l.kind == Kind::Raw) {
        if (!cur) fail(l, "EPOCH", "'EPOCH = ...' before the covariance rows", gotText(l.text));
        if (row >= 6) fail(l, "covariance", "6 rows then EPOCH or COVARIANCE_STOP", gotText(l.text));
        const auto tok = text::words(l.text);
        if (tok.size() != static_cast<std::size_t>(row + 1)) {
          fail(l, "covariance", std::to_string(row + 1) + " values on lower-triangle row " +
                                    std::to_string(row + 1),
               "got " + std::to_string(tok.size()));
        }
        // km^2, km^2/s, km^2/s^2 -> m^2, m^2/s, m^2/s^2: one factor 1e6 for every element.
        for (int c = 0; c <= row; ++c) {
          const double v = parseSi(tok[static_cast<std::size_t>(c)], kKm2ToM2, source_, l.number, "covariance");
          cur->covariance_si(row, c) = v;
          cur->covariance_si(c, row) = v;
        }
        ++row;
      } else {
        fail(l, "COVARIANCE_STOP",
             "COVARIANCE_STOP closing the COVARIANCE_START of line " + std::to_string(start_line),
             gotText(l.text));
      }
    }
    throw InputError(source_, last_line_, "COVARIANCE_STOP",
                     "COVARIANCE_STOP closing the COVARIANCE_START of line " + std::to_string(start_line),
                     "end of file reached");
  }

  const std::string& source_;
  std::vector<Line> lines_;
  std::size_t last_line_ = 0;
};

// ---- writer helpers -----------------------------------------------------------------

void checkSingleLine(const std::string& text, const char* field) {
  if (text.find_first_of("\r\n") != std::string::npos) {
    throw InputError("(OEM in memory)", 0, field, "a single line of text");
  }
}

}  // namespace

// ---- OemSegment -----------------------------------------------------------------------

std::optional<FrameId> OemSegment::lnssFrame() const {
  const auto c = centreOf(metadata.center_name);
  const auto a = axesOf(metadata.ref_frame);
  if (!c || !a) return std::nullopt;
  switch (*c) {
    case Centre::Earth:
      if (*a == Axes::Icrs || *a == Axes::Eme2000 || *a == Axes::Mod || *a == Axes::Tod) return FrameId::GCRF;
      if (*a == Axes::Itrf) return FrameId::ITRF;
      if (*a == Axes::Teme) return FrameId::TEME;
      return std::nullopt;
    case Centre::Moon:
      if (*a == Axes::Icrs || *a == Axes::Eme2000 || *a == Axes::Mod || *a == Axes::Tod) return FrameId::MoonInertial;
      if (*a == Axes::MoonPa) return FrameId::MoonPA;
      if (*a == Axes::MoonMe) return FrameId::MoonME;
      return std::nullopt;
    case Centre::SolarSystemBarycentre:
      if ((*a == Axes::Icrs && upper(metadata.ref_frame) != "GCRF") || *a == Axes::Eme2000) return FrameId::ICRF;
      return std::nullopt;
    case Centre::EarthMoonBarycentre:
      return std::nullopt;
  }
  return std::nullopt;
}

Trajectory OemSegment::trajectory(std::optional<InterpolationSettings> override_settings) const {
  const auto frame = lnssFrame();
  if (!frame) {
    const bool emb = centreOf(metadata.center_name) == Centre::EarthMoonBarycentre;
    throw InputError(source, meta_start_line, emb ? "CENTER_NAME" : "REF_FRAME",
                     "a CENTER_NAME/REF_FRAME pair with an lnss frame (EARTH with ICRF/GCRF/EME2000/"
                     "ITRF/TEME, MOON with ICRF/GCRF/EME2000/MOON_PA/MOON_ME, SOLAR SYSTEM "
                     "BARYCENTER with ICRF)",
                     gotText(metadata.center_name + " / " + metadata.ref_frame) +
                         (emb ? "; lnss cannot convert Earth-Moon-barycentre states" : ""));
  }
  InterpolationSettings s;
  if (override_settings) {
    s = *override_settings;
  } else if (metadata.interpolation) {
    const std::string u = upper(*metadata.interpolation);
    if (u == "LAGRANGE") {
      s.method = InterpolationMethod::Lagrange;
      s.lagrange_degree = metadata.interpolation_degree.value_or(7);
    } else if (u == "LINEAR") {
      s.method = InterpolationMethod::Lagrange;
      s.lagrange_degree = 1;
    }
  }
  std::vector<Trajectory::Node> nodes;
  nodes.reserve(lines.size());
  // Accelerations feed the quintic Hermite only when every line has them (else they are left out).
  const bool all_acc = std::all_of(lines.begin(), lines.end(), [](const OemDataLine& d) { return d.acceleration_mps2.has_value(); });
  for (const OemDataLine& d : lines) nodes.push_back({d.epoch, d.pv, all_acc ? d.acceleration_mps2 : std::nullopt});
  // EME2000 / MOD / TOD: to ICRS axes, x_ICRS = R^T x_file at each epoch (the axes' own rotation
  // rate, < 1e-11 rad/s from precession-nutation, is left out of the velocities: < 0.1 mm/s at
  // 7 000 km, 3 mm/s at lunar distance).
  if (const auto a = axesOf(metadata.ref_frame); a == Axes::Eme2000 || a == Axes::Mod || a == Axes::Tod) {
    const Eigen::Matrix3d bias = gcrsToEme2000();
    for (Trajectory::Node& n : nodes) {
      const Eigen::Matrix3d Rt = (*a == Axes::Eme2000 ? bias : *a == Axes::Mod ? gcrsToMeanOfDate(n.epoch) : gcrsToTrueOfDate(n.epoch)).transpose();
      n.pv.position_m = Rt * n.pv.position_m;
      n.pv.velocity_mps = Rt * n.pv.velocity_mps;
      if (n.acceleration_mps2) n.acceleration_mps2 = Rt * *n.acceleration_mps2;
    }
  }
  return Trajectory(*frame, std::move(nodes), s, source.empty() ? metadata.object_name : source);
}

namespace {
//! GCRS -> the classical axes of `a` at t (identity for ICRS axes).
Eigen::Matrix3d icrsToAxes(Axes a, const Epoch& t) {
  if (a == Axes::Eme2000) return gcrsToEme2000();
  if (a == Axes::Mod) return gcrsToMeanOfDate(t);
  if (a == Axes::Tod) return gcrsToTrueOfDate(t);
  return Eigen::Matrix3d::Identity();
}
}  // namespace

Eigen::Matrix<double, 6, 6> OemSegment::covarianceInTrajectoryAxes(std::size_t index, const Trajectory& trajectory) const {
  const OemCovariance& c = covariances.at(index);
  const std::string cf = upper(c.cov_ref_frame.value_or(metadata.ref_frame));
  const auto frame = lnssFrame();
  const bool inertial_segment = frame && (*frame == FrameId::GCRF || *frame == FrameId::MoonInertial || *frame == FrameId::ICRF);
  Eigen::Matrix3d A;  // covariance axes -> trajectory axes
  if (cf == "RTN" || cf == "RSW" || cf == "TNW") {
    const PosVel pv = trajectory.state(c.epoch);  // in the trajectory's axes
    const Eigen::Vector3d h = pv.position_m.cross(pv.velocity_mps).normalized();
    const Eigen::Vector3d first = cf == "TNW" ? pv.velocity_mps.normalized() : pv.position_m.normalized();
    A.col(0) = first;
    A.col(1) = h.cross(first);
    A.col(2) = h;
  } else if (const auto ca = axesOf(cf);
             inertial_segment && ca && (*ca == Axes::Icrs || *ca == Axes::Eme2000 || *ca == Axes::Mod || *ca == Axes::Tod)) {
    A = icrsToAxes(*ca, c.epoch).transpose();
  } else if (cf == upper(metadata.ref_frame)) {
    A = Eigen::Matrix3d::Identity();  // the segment's own (rotating) axes, as its states
  } else {
    throw InputError(source, meta_start_line, "COV_REF_FRAME",
                     "the segment's REF_FRAME, an inertial frame (ICRF, GCRF, EME2000, MOD, TOD) for an inertial segment, RTN, RSW or TNW",
                     gotText(cf));
  }
  Eigen::Matrix<double, 6, 6> M = Eigen::Matrix<double, 6, 6>::Zero();
  M.topLeftCorner<3, 3>() = A;
  M.bottomRightCorner<3, 3>() = A;
  return M * c.covariance_si * M.transpose();
}

// ---- reading --------------------------------------------------------------------------

namespace detail {
OemFile parseOemKvn(std::string_view text, const std::string& source, const std::vector<std::size_t>* reported_lines) {
  return Parser(text, source, reported_lines).run();
}
}  // namespace detail

OemFile parseOem(std::string_view text, const std::string& source) {
  return detail::looksLikeXml(text) ? detail::parseOemXml(text, source) : detail::parseOemKvn(text, source);
}

OemFile readOem(const std::string& path) {
  return parseOem(readFileText(path, "a readable OEM file", "file"), path);
}

// ---- writing --------------------------------------------------------------------------

std::string formatOem(const OemFile& file, const OemWriteOptions& options) {
  const int dec = std::clamp(options.epoch_decimals, 0, 12);
  std::string out;
  auto kv = [&](const char* key, const std::string& value) {
    checkSingleLine(value, key);
    out += key;
    out += " = ";
    out += value;
    out += '\n';
  };
  auto comments = [&](const std::vector<std::string>& cs) {
    for (const std::string& c : cs) {
      checkSingleLine(c, "COMMENT");
      out += c.empty() ? "COMMENT\n" : "COMMENT " + c + "\n";
    }
  };
  kv("CCSDS_OEM_VERS", file.header.version.empty() ? "2.0" : file.header.version);
  comments(file.header.comments);
  if (file.header.classification) kv("CLASSIFICATION", *file.header.classification);
  kv("CREATION_DATE", file.header.creation_date.toIso8601(TimeScale::UTC, dec));
  kv("ORIGINATOR", file.header.originator);
  if (file.header.message_id) kv("MESSAGE_ID", *file.header.message_id);
  for (const OemSegment& seg : file.segments) {
    const OemMetadata& m = seg.metadata;
    const TimeScale ts = m.time_system;
    auto iso = [&](const Epoch& e) { return toFileTime(e, m.coordinate_time).toIso8601(ts, dec); };
    out += "\nMETA_START\n";
    comments(m.comments);
    kv("OBJECT_NAME", m.object_name);
    kv("OBJECT_ID", m.object_id);
    kv("CENTER_NAME", m.center_name);
    kv("REF_FRAME", m.ref_frame);
    if (m.ref_frame_epoch) kv("REF_FRAME_EPOCH", iso(*m.ref_frame_epoch));
    kv("TIME_SYSTEM", timeSystemName(ts, m.coordinate_time));
    kv("START_TIME", iso(m.start_time));
    if (m.useable_start_time) kv("USEABLE_START_TIME", iso(*m.useable_start_time));
    if (m.useable_stop_time) kv("USEABLE_STOP_TIME", iso(*m.useable_stop_time));
    kv("STOP_TIME", iso(m.stop_time));
    if (m.interpolation) kv("INTERPOLATION", *m.interpolation);
    if (m.interpolation_degree) kv("INTERPOLATION_DEGREE", std::to_string(*m.interpolation_degree));
    for (const auto& [k, v] : m.user_defined) kv(k.c_str(), v);
    out += "META_STOP\n\n";
    comments(seg.data_comments);
    for (const OemDataLine& d : seg.lines) {
      out += iso(d.epoch);
      for (int k = 0; k < 3; ++k) out += ' ' + siToText(d.pv.position_m[k], kKmToM);
      for (int k = 0; k < 3; ++k) out += ' ' + siToText(d.pv.velocity_mps[k], kKmToM);
      if (d.acceleration_mps2) {
        for (int k = 0; k < 3; ++k) out += ' ' + siToText((*d.acceleration_mps2)[k], kKmToM);
      }
      out += '\n';
    }
    if (!seg.covariances.empty()) {
      out += "\nCOVARIANCE_START\n";
      for (const OemCovariance& c : seg.covariances) {
        comments(c.comments);
        kv("EPOCH", iso(c.epoch));
        if (c.cov_ref_frame) kv("COV_REF_FRAME", *c.cov_ref_frame);
        for (int r = 0; r < 6; ++r) {
          for (int col = 0; col <= r; ++col) {
            if (col > 0) out += ' ';
            out += siToText(c.covariance_si(r, col), kKm2ToM2);
          }
          out += '\n';
        }
      }
      out += "COVARIANCE_STOP\n";
    }
  }
  // The writer never emits what its reader rejects (epochs merged by rounding, empty values...).
  // (The XML check parses the translated KVN with the same grammar, so one parse covers both.)
  if (options.format == OemFormat::Xml) {
    std::string xml = detail::kvnToXml(out);
    (void)detail::parseOemXml(xml, "(OEM XML being written)");
    return xml;
  }
  (void)detail::parseOemKvn(out, "(OEM being written)");
  return out;
}

void writeOem(const std::string& path, const OemFile& file, const OemWriteOptions& options) {
  writeFileAtomically(path, formatOem(file, options));
}

// ---- building from a Trajectory ----------------------------------------------------------

OemSegment oemSegmentFrom(const Trajectory& traj, const OemObject& object, TimeScale time_system) {
  OemSegment seg;
  OemMetadata& m = seg.metadata;
  m.object_name = object.name;
  m.object_id = object.id;
  switch (traj.frame()) {
    case FrameId::GCRF: m.center_name = "EARTH"; m.ref_frame = "GCRF"; break;
    case FrameId::MoonInertial: m.center_name = "MOON"; m.ref_frame = "ICRF"; break;
    case FrameId::ICRF: m.center_name = "SOLAR SYSTEM BARYCENTER"; m.ref_frame = "ICRF"; break;
    case FrameId::ITRF: m.center_name = "EARTH"; m.ref_frame = "ITRF2000"; break;
    case FrameId::TEME: m.center_name = "EARTH"; m.ref_frame = "TEME"; break;
    case FrameId::MoonPA: m.center_name = "MOON"; m.ref_frame = "MOON_PA"; break;
    case FrameId::MoonME: m.center_name = "MOON"; m.ref_frame = "MOON_ME"; break;
    case FrameId::EarthMoonRotating:
      throw InputError(traj.dataset(), 0, "REF_FRAME",
                       "a frame with a CCSDS REF_FRAME (EarthMoonRotating has none)");
  }
  m.time_system = time_system;
  const auto [t0, t1] = traj.span();
  m.start_time = t0;
  m.stop_time = t1;
  if (traj.interpolation().method == InterpolationMethod::Lagrange) {
    m.interpolation = "LAGRANGE";
    m.interpolation_degree = traj.interpolation().lagrange_degree;
  } else {
    m.interpolation = "HERMITE";
    m.interpolation_degree = traj.hasAccelerations() ? 5 : 3;
  }
  seg.lines.reserve(traj.size());
  for (const Trajectory::Node& n : traj.nodes()) seg.lines.push_back({n.epoch, n.pv, n.acceleration_mps2});
  return seg;
}

OemFile makeOem(std::vector<OemSegment> segments, std::string originator, const Epoch& creation_date,
                std::vector<std::string> comments) {
  OemFile f;
  f.header.version = "2.0";
  f.header.comments = std::move(comments);
  f.header.creation_date = creation_date;
  f.header.originator = std::move(originator);
  f.segments = std::move(segments);
  return f;
}

}  // namespace lnss::orbit
