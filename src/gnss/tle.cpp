// TLE reader: column layout after the Space-Track "Basic Description of the Two Line Element
// Set Format" and CelesTrak's "NORAD Two-Line Element Set Format" (T.S. Kelso).
//
//   Line 1                                   Line 2
//   01     line number "1"                   01     line number "2"
//   03-07  catalog number                    03-07  catalog number
//   08     classification (U/C/S)            09-16  inclination [deg]
//   10-17  international designator          18-25  RAAN [deg]
//   19-20  epoch year (2 digits)             27-33  eccentricity (leading "0." implied)
//   21-32  epoch day of year                 35-42  argument of perigee [deg]
//   34-43  ndot/2 [rev/d^2]                  44-51  mean anomaly [deg]
//   45-52  nddot/6 [rev/d^3] (implied dec.)  53-63  mean motion [rev/d]
//   54-61  B* [1/ER] (implied decimal)       64-68  revolution number at epoch
//   63     ephemeris type                    69     checksum (mod 10)
//   65-68  element set number
//   69     checksum (mod 10)
#include "lnss/gnss/tle.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <sstream>

#include "lnss/core/error.hpp"
#include "lnss/core/text.hpp"
#include "lnss/core/units.hpp"

namespace lnss::gnss {
namespace {

constexpr std::size_t kTleColumns = 69;

struct LineContext {
  const std::string& file;
  std::size_t line;  //!< 1-based line number in `file`
};

[[noreturn]] void fail(const LineContext& ctx, const std::string& field, const std::string& expected,
                       const std::string& detail = {}) {
  throw InputError(ctx.file, ctx.line, field, expected, detail);
}

std::string quoted(std::string_view s) {
  std::string out = "got '";
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u < 0x7f) {
      out += c;
    } else {
      static constexpr char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[u >> 4];
      out += kHex[u & 0xf];
    }
  }
  out += "'";
  return out;
}

//! Columns [first, last], 1-based and inclusive as in the format documents.
std::string_view cols(std::string_view line, std::size_t first, std::size_t last) {
  return line.substr(first - 1, last - first + 1);
}

using text::trim;
using text::trimRight;

bool isDigit(char c) { return c >= '0' && c <= '9'; }

//! A decimal number "[sign]ddd[.ddd]" possibly padded with blanks; no exponent.
double parseDecimal(const LineContext& ctx, std::string_view field_text, const char* field,
                    bool allow_sign) {
  std::string_view s = trim(field_text);
  const std::string expected = allow_sign ? "a signed decimal number" : "a decimal number";
  if (s.empty()) fail(ctx, field, expected, "got a blank field");
  char buf[32];
  std::size_t n = 0;
  std::size_t i = 0;
  if (s[0] == '+' || s[0] == '-') {
    if (!allow_sign) fail(ctx, field, expected, quoted(field_text));
    if (s[0] == '-') buf[n++] = '-';
    i = 1;
  }
  bool digits = false;
  bool point = false;
  for (; i < s.size(); ++i) {
    const char c = s[i];
    if (isDigit(c)) {
      digits = true;
    } else if (c == '.' && !point) {
      point = true;
    } else {
      fail(ctx, field, expected, quoted(field_text));
    }
    if (n + 1 >= sizeof(buf)) fail(ctx, field, expected, quoted(field_text));
    buf[n++] = c;
  }
  if (!digits) fail(ctx, field, expected, quoted(field_text));
  double value = 0.0;
  const auto res = std::from_chars(buf, buf + n, value);
  if (res.ec != std::errc() || res.ptr != buf + n || !std::isfinite(value))
    fail(ctx, field, expected, quoted(field_text));
  return value;
}

//! A non-negative integer, right-justified in its columns (leading blanks allowed).
int parseUnsigned(const LineContext& ctx, std::string_view field_text, const char* field) {
  std::string_view s = field_text;
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  if (s.empty()) fail(ctx, field, "a right-justified integer", "got a blank field");
  int value = 0;
  for (char c : s) {
    if (!isDigit(c)) fail(ctx, field, "a right-justified integer", quoted(field_text));
    value = value * 10 + (c - '0');  // at most 5 digits: no overflow
  }
  return value;
}

//! Implied-decimal exponent field "SMMMMMSE": mantissa sign, 5 digits, exponent sign+digit,
//! value = +-0.MMMMM * 10^(+-E), e.g. " 00000-0" = 0, "-25591-4" = -0.25591e-4.
double parseImpliedDecimal(const LineContext& ctx, std::string_view f, const char* field) {
  static const std::string kExpected = "an implied-decimal field like ' 12345-4'";
  const char sign = f[0];
  if (sign != ' ' && sign != '+' && sign != '-') fail(ctx, field, kExpected, quoted(f));
  for (std::size_t i = 1; i <= 5; ++i)
    if (!isDigit(f[i])) fail(ctx, field, kExpected, quoted(f));
  const char esign = f[6];
  if (esign != '+' && esign != '-' && esign != ' ') fail(ctx, field, kExpected, quoted(f));
  if (!isDigit(f[7])) fail(ctx, field, kExpected, quoted(f));
  // Built as the text "[-]0.MMMMM" and scaled by pow(10, E), the same arithmetic as the
  // reference readers, so the doubles agree bit for bit.
  char buf[8] = {'-', '0', '.', f[1], f[2], f[3], f[4], f[5]};
  const char* begin = sign == '-' ? buf : buf + 1;
  double mantissa = 0.0;
  std::from_chars(begin, buf + 8, mantissa);
  const int exponent = (esign == '-' ? -1 : 1) * (f[7] - '0');
  return mantissa * std::pow(10.0, exponent);
}

int parseCatalogNumber(const LineContext& ctx, std::string_view f) {
  // Alpha-5: a letter (A-Z without I and O) replaces the leading digit: A=10 ... Z=33.
  const char c0 = f[0];
  if (c0 >= 'A' && c0 <= 'Z' && c0 != 'I' && c0 != 'O') {
    int lead = 10 + (c0 - 'A');
    if (c0 > 'I') --lead;
    if (c0 > 'O') --lead;
    for (std::size_t i = 1; i < 5; ++i)
      if (!isDigit(f[i])) fail(ctx, "catalog number", "5 digits or Alpha-5", quoted(f));
    return lead * 10000 + parseUnsigned(ctx, f.substr(1), "catalog number");
  }
  return parseUnsigned(ctx, f, "catalog number");
}

//! Cuts the line end, checks length, characters, line number and checksum.
std::string_view checkLine(const LineContext& ctx, std::string_view raw, char number) {
  std::string_view line = trimRight(raw);
  if (line.size() != kTleColumns) {
    fail(ctx, "line length", std::to_string(kTleColumns) + " columns",
         "got " + std::to_string(line.size()) + (line.size() < kTleColumns ? " (truncated)" : ""));
  }
  for (std::size_t i = 0; i < line.size(); ++i) {
    const auto u = static_cast<unsigned char>(line[i]);
    if (u < 0x20 || u >= 0x7f)
      fail(ctx, "column " + std::to_string(i + 1), "a printable ASCII character",
           quoted(line.substr(i, 1)));
  }
  if (line[0] != number || line[1] != ' ')
    fail(ctx, "line number", std::string(1, number), quoted(line.substr(0, 2)));
  const int sum = tleChecksum(line);
  if (!isDigit(line[68]) || line[68] - '0' != sum)
    fail(ctx, "checksum", std::to_string(sum), quoted(line.substr(68, 1)));
  return line;
}

void checkBlank(const LineContext& ctx, std::string_view line, std::initializer_list<int> columns) {
  for (int c : columns)
    if (line[static_cast<std::size_t>(c - 1)] != ' ')
      fail(ctx, "column " + std::to_string(c), "a blank separator",
           quoted(line.substr(static_cast<std::size_t>(c - 1), 1)));
}

double checkRange(const LineContext& ctx, double v, double lo, double hi, bool hi_open,
                  const char* field, const char* expected) {
  if (!(v >= lo && (hi_open ? v < hi : v <= hi))) {
    std::ostringstream os;
    os.precision(17);
    os << "got " << v;
    fail(ctx, field, expected, os.str());
  }
  return v;
}

bool isLeap(int y) { return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0; }

Epoch tleEpoch(const LineContext& ctx, int year, double day_of_year) {
  const int days_in_year = isLeap(year) ? 366 : 365;
  checkRange(ctx, day_of_year, 1.0, days_in_year + 1.0, true, "epoch day",
             "a day of year in [1, days in year + 1)");
  const double whole = std::floor(day_of_year);
  int doy = static_cast<int>(whole);
  static constexpr int kMonthDays[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  int month = 1;
  for (; month <= 12; ++month) {
    const int md = kMonthDays[month - 1] + (month == 2 && isLeap(year) ? 1 : 0);
    if (doy <= md) break;
    doy -= md;
  }
  // Midnight of the calendar day in UTC, plus the day fraction in SI seconds (a leap second
  // can only fall at the very end of the day, which a fraction < 1 never reaches). UTC is
  // undefined before 1960: epochs of 1957-1959 are read on the TAI scale instead (TAI was set
  // equal to UT2 on 1958-01-01, so the error is below 2 s).
  const TimeScale scale = year >= 1960 ? TimeScale::UTC : TimeScale::TAI;
  try {
    const Epoch midnight = Epoch::fromCalendar(CalendarDate{year, month, doy, 0, 0, 0.0}, scale);
    return midnight + Duration::seconds((day_of_year - whole) * units::kDay);
  } catch (const InputError& e) {
    fail(ctx, "epoch", "a representable UTC epoch", e.what());
  }
}

}  // namespace

int tleChecksum(std::string_view line) {
  int sum = 0;
  const std::size_t n = std::min<std::size_t>(line.size(), kTleColumns - 1);
  for (std::size_t i = 0; i < n; ++i) {
    const char c = line[i];
    if (isDigit(c)) sum += c - '0';
    else if (c == '-') sum += 1;
  }
  return sum % 10;
}

TleElements parseTle(std::string_view line1_raw, std::string_view line2_raw, std::string_view name,
                     const std::string& file, std::size_t first_line) {
  const LineContext c1{file, first_line};
  const LineContext c2{file, first_line + 1};
  const std::string_view l1 = checkLine(c1, line1_raw, '1');
  const std::string_view l2 = checkLine(c2, line2_raw, '2');
  checkBlank(c1, l1, {9, 18, 33, 44, 53, 62, 64});
  checkBlank(c2, l2, {8, 17, 26, 34, 43, 52});

  TleElements e;
  name = trim(name);
  if (name.size() >= 2 && name[0] == '0' && name[1] == ' ') name = trim(name.substr(2));
  e.name = std::string(name);

  e.catalog_number = parseCatalogNumber(c1, cols(l1, 3, 7));
  const int catalog2 = parseCatalogNumber(c2, cols(l2, 3, 7));
  if (catalog2 != e.catalog_number)
    fail(c2, "catalog number", "the catalog number of line 1 (" + std::to_string(e.catalog_number) + ")",
         "got " + std::to_string(catalog2));
  e.classification = l1[7];
  if (e.classification != 'U' && e.classification != 'C' && e.classification != 'S')
    fail(c1, "classification", "U, C or S", quoted(cols(l1, 8, 8)));
  e.intl_designator = std::string(trim(cols(l1, 10, 17)));

  const std::string_view yy = cols(l1, 19, 20);
  if (!isDigit(yy[0]) || !isDigit(yy[1])) fail(c1, "epoch year", "two digits", quoted(yy));
  const int two_digit_year = (yy[0] - '0') * 10 + (yy[1] - '0');
  e.epoch_year = two_digit_year < 57 ? 2000 + two_digit_year : 1900 + two_digit_year;
  e.epoch_day_of_year = parseDecimal(c1, cols(l1, 21, 32), "epoch day", false);
  e.epoch = tleEpoch(c1, e.epoch_year, e.epoch_day_of_year);

  e.ndot_over_2_rev_per_day2 = parseDecimal(c1, cols(l1, 34, 43), "ndot/2", true);
  e.nddot_over_6_rev_per_day3 = parseImpliedDecimal(c1, cols(l1, 45, 52), "nddot/6");
  e.bstar_per_earth_radii = parseImpliedDecimal(c1, cols(l1, 54, 61), "bstar");
  const char eph = l1[62];
  if (eph != ' ' && !isDigit(eph)) fail(c1, "ephemeris type", "a digit", quoted(cols(l1, 63, 63)));
  e.ephemeris_type = eph == ' ' ? 0 : eph - '0';
  e.element_set_number = parseUnsigned(c1, cols(l1, 65, 68), "element set number");

  const double incl_deg = checkRange(c2, parseDecimal(c2, cols(l2, 9, 16), "inclination", false), 0.0,
                                     180.0, false, "inclination", "degrees in [0, 180]");
  const double raan_deg = checkRange(c2, parseDecimal(c2, cols(l2, 18, 25), "raan", false), 0.0,
                                     360.0, false, "raan", "degrees in [0, 360]");
  const std::string_view ecc = cols(l2, 27, 33);
  for (char ch : ecc)
    if (!isDigit(ch)) fail(c2, "eccentricity", "7 digits (leading decimal point implied)", quoted(ecc));
  char ebuf[9] = {'0', '.', ecc[0], ecc[1], ecc[2], ecc[3], ecc[4], ecc[5], ecc[6]};
  std::from_chars(ebuf, ebuf + 9, e.eccentricity);  // in [0, 1) by construction
  const double argp_deg = checkRange(c2, parseDecimal(c2, cols(l2, 35, 42), "argument of perigee", false),
                                     0.0, 360.0, false, "argument of perigee", "degrees in [0, 360]");
  const double m_deg = checkRange(c2, parseDecimal(c2, cols(l2, 44, 51), "mean anomaly", false), 0.0,
                                  360.0, false, "mean anomaly", "degrees in [0, 360]");
  // 20 rev/d is well above any orbit clear of the Earth's surface (~17 rev/d).
  e.mean_motion_rev_per_day = checkRange(c2, parseDecimal(c2, cols(l2, 53, 63), "mean motion", false),
                                         1e-8, 20.0, true, "mean motion", "rev/day in (0, 20)");
  e.revolution_number = parseUnsigned(c2, cols(l2, 64, 68), "revolution number");

  e.inclination_rad = incl_deg * units::kDegree;
  e.raan_rad = raan_deg * units::kDegree;
  e.arg_perigee_rad = argp_deg * units::kDegree;
  e.mean_anomaly_rad = m_deg * units::kDegree;
  e.line1 = std::string(l1);
  e.line2 = std::string(l2);
  return e;
}

std::vector<TleElements> parseTleText(std::string_view text, const std::string& file) {
  std::vector<TleElements> out;
  // Split into lines once (string_views into `text`).
  std::vector<std::string_view> lines;
  lines.reserve(text.size() / 60 + 1);
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) nl = text.size();
    lines.push_back(text.substr(pos, nl - pos));
    pos = nl + 1;
  }
  out.reserve(lines.size() / 3 + 1);
  const auto isDataLine = [](std::string_view l, char number) {
    return l.size() >= 2 && l[0] == number && l[1] == ' ';
  };
  std::size_t i = 0;
  while (i < lines.size()) {
    const std::string_view cur = trimRight(lines[i]);
    if (cur.empty()) {
      ++i;
      continue;
    }
    std::string_view name;
    std::size_t l1_index = i;
    if (isDataLine(cur, '2')) {
      const LineContext ctx{file, i + 1};
      fail(ctx, "line number", "1 (or a name line) to start a set", "got a line 2");
    }
    if (!isDataLine(cur, '1')) {
      name = cur;
      for (char ch : name) {
        const auto u = static_cast<unsigned char>(ch);
        if (u < 0x20 || u >= 0x7f)
          fail(LineContext{file, i + 1}, "name", "printable ASCII", quoted(name));
      }
      l1_index = i + 1;
      if (l1_index >= lines.size())
        fail(LineContext{file, l1_index + 1}, "line number", "1 after the name line", "got end of file");
    }
    const std::size_t l2_index = l1_index + 1;
    if (l2_index >= lines.size())
      fail(LineContext{file, l2_index + 1}, "line number", "2 after line 1", "got end of file");
    out.push_back(parseTle(lines[l1_index], lines[l2_index], name, file, l1_index + 1));
    i = l2_index + 1;
  }
  return out;
}

std::vector<TleElements> readTleFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), 0, "file", "a readable TLE file", "cannot open it");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(path.string(), 0, "file", "a readable TLE file", "read error");
  return parseTleText(text, path.string());
}

}  // namespace lnss::gnss
