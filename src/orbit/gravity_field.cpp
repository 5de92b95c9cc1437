#include "lnss/orbit/gravity_field.hpp"
#include "lnss/core/read_file.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "lnss/core/error.hpp"
#include "lnss/core/text.hpp"

namespace lnss::orbit {

namespace {

// Largest degree any reader accepts: GRGM1200A is 1200; 2190 is EGM2008's. Bounds memory.
constexpr int kMaxReadableDegree = 2190;
// Physical ranges (found by fuzzing: R = 1e107 m overflows the recursion to inf): GM up to
// 1e21 m^3/s^2 (the Sun's is 1.3e20), radius 1 m .. 1e9 m (the Sun's is 7e8 m), and
// |C̄nm|, |S̄nm| <= 1 for fully normalised coefficients (real fields: < 1e-3 above n = 0).
constexpr double kMaxGm_m3ps2 = 1e21, kMinRadius_m = 1.0, kMaxRadius_m = 1e9;
bool plausibleGm(double gm) { return gm > 0 && gm <= kMaxGm_m3ps2; }
bool plausibleRadius(double r) { return r >= kMinRadius_m && r <= kMaxRadius_m; }

void checkCoefficient(const std::string& source, std::size_t line, const char* field, double v) {
  if (!(std::abs(v) <= 1.0)) {
    throw InputError(source, line, field, "|value| <= 1 (a fully normalised coefficient)",
                     "got " + std::to_string(v));
  }
}

using text::trim;

// A finite double, the whole field consumed; Fortran D/d exponents accepted, leading '+' too.
bool parseDouble(std::string_view s, double& out) {
  s = trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty() || s.size() > 64) return false;
  char buf[65];
  for (std::size_t i = 0; i < s.size(); ++i) buf[i] = (s[i] == 'D' || s[i] == 'd') ? 'e' : s[i];
  const auto r = std::from_chars(buf, buf + s.size(), out, std::chars_format::general);
  return r.ec == std::errc() && r.ptr == buf + s.size() && std::isfinite(out);
}

bool parseInt(std::string_view s, int& out) {
  s = trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

// Splits text into lines (LF or CRLF); the last line may lack a newline.
std::vector<std::string_view> splitLines(std::string_view text) {
  std::vector<std::string_view> lines;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view l = text.substr(pos, end - pos);
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    lines.push_back(l);
    pos = end + 1;
  }
  return lines;
}

std::vector<std::string_view> splitWords(std::string_view s) {
  std::vector<std::string_view> w;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\r')) ++i;
    std::size_t j = i;
    while (j < s.size() && s[j] != ' ' && s[j] != '\t' && s[j] != '\r') ++j;
    if (j > i) w.push_back(s.substr(i, j - i));
    i = j;
  }
  return w;
}

// Columns [first, last] (1-based, inclusive) of a line; shorter lines give what is there.
std::string_view columns(std::string_view line, std::size_t first, std::size_t last) {
  if (line.size() < first) return {};
  return line.substr(first - 1, std::min(last, line.size()) - (first - 1));
}

std::string quoted(std::string_view s) {
  if (s.size() > 40) return "'" + std::string(s.substr(0, 40)) + "...'";
  return "'" + std::string(s) + "'";
}

// Unnormalised -> fully normalised factor 1/N_nm, N_nm = sqrt((2-δ)(2n+1)(n-m)!/(n+m)!),
// through lgamma so that high degrees do not overflow.
double inverseNormalisation(int n, int m) {
  const double log_n2 = std::log((m == 0 ? 1.0 : 2.0) * (2.0 * n + 1.0)) + std::lgamma(n - m + 1.0) -
                        std::lgamma(n + m + 1.0);
  return std::exp(-0.5 * log_n2);
}

std::string readWholeFile(const std::filesystem::path& file) {
  return readFileText(file, "a readable gravity-field file", "file");
}

void checkDegreeOrder(const std::string& source, std::size_t line, int degree, int order,
                      const std::string& field) {
  if (degree < 0 || degree > kMaxReadableDegree) {
    throw InputError(source, line, field, "a degree in 0.." + std::to_string(kMaxReadableDegree),
                     "got " + std::to_string(degree));
  }
  if (order < 0 || order > degree) {
    throw InputError(source, line, "order", "an order in 0..degree (" + std::to_string(degree) + ")",
                     "got " + std::to_string(order));
  }
}

}  // namespace

GravityField GravityField::zeros(int degree, int order, double gm_m3ps2, double radius_m) {
  GravityField f;
  f.gm_m3ps2 = gm_m3ps2;
  f.radius_m = radius_m;
  f.degree = degree;
  f.order = order;
  f.c.assign(index(degree, degree) + 1, 0.0);
  f.s.assign(index(degree, degree) + 1, 0.0);
  f.c[0] = 1.0;
  f.tide_system = "unknown";
  return f;
}

GravityField GravityField::truncated(int n, int m) const {
  if (n < 0 || n > degree) {
    throw InputError(name, 0, "degree", "0.." + std::to_string(degree) + " (the field's degree)",
                     "got " + std::to_string(n));
  }
  if (m < 0 || m > order) {
    throw InputError(name, 0, "order", "0.." + std::to_string(order) + " (the field's order)",
                     "got " + std::to_string(m));
  }
  m = std::min(m, n);
  GravityField t = zeros(n, m, gm_m3ps2, radius_m);
  t.name = name;
  t.frame = frame;
  t.tide_system = tide_system;
  for (int k = 0; k <= n; ++k) {
    for (int j = 0; j <= std::min(k, m); ++j) {
      t.c[index(k, j)] = cnm(k, j);
      t.s[index(k, j)] = snm(k, j);
    }
  }
  t.c[0] = 1.0;
  return t;
}

// ---- GMAT .cof -----------------------------------------------------------------------------

GravityField parseCof(std::string_view text, const std::string& source) {
  const std::vector<std::string_view> lines = splitLines(text);
  GravityField f;
  bool have_header = false, normalised = true, ended = false;
  for (std::size_t i = 0; i < lines.size() && !ended; ++i) {
    const std::string_view l = lines[i];
    const std::size_t ln = i + 1;
    if (l.rfind("POTFIELD", 0) == 0) {
      if (have_header) throw InputError(source, ln, "POTFIELD", "one POTFIELD line", "found a second one");
      int degree = 0, order = 0;
      double gm = 0, radius = 0, flag = 0;
      if (!parseInt(columns(l, 9, 11), degree))
        throw InputError(source, ln, "degree", "an integer in columns 9-11", "got " + quoted(columns(l, 9, 11)));
      if (!parseInt(columns(l, 12, 14), order))
        throw InputError(source, ln, "order", "an integer in columns 12-14", "got " + quoted(columns(l, 12, 14)));
      checkDegreeOrder(source, ln, degree, order, "degree");
      if (!parseDouble(columns(l, 18, 38), gm) || !plausibleGm(gm))
        throw InputError(source, ln, "GM", "a GM in (0, 1e21] m^3/s^2 in columns 18-38",
                         "got " + quoted(columns(l, 18, 38)));
      if (!parseDouble(columns(l, 39, 59), radius) || !plausibleRadius(radius))
        throw InputError(source, ln, "radius", "a radius in [1, 1e9] m in columns 39-59",
                         "got " + quoted(columns(l, 39, 59)));
      if (!parseDouble(columns(l, 60, 80), flag) || !(flag == 0.0 || flag == 1.0))
        throw InputError(source, ln, "normalization", "1 (fully normalised) or 0 in columns 60-80",
                         "got " + quoted(columns(l, 60, 80)));
      normalised = flag == 1.0;
      f = GravityField::zeros(degree, order, gm, radius);
      have_header = true;
    } else if (l.rfind("RECOEF", 0) == 0) {
      if (!have_header) throw InputError(source, ln, "POTFIELD", "a POTFIELD line before the first RECOEF");
      int n = 0, m = 0;
      if (!parseInt(columns(l, 7, 11), n))
        throw InputError(source, ln, "n", "an integer in columns 7-11", "got " + quoted(columns(l, 7, 11)));
      if (!parseInt(columns(l, 12, 14), m))
        throw InputError(source, ln, "m", "an integer in columns 12-14", "got " + quoted(columns(l, 12, 14)));
      if (n < 0 || n > f.degree)
        throw InputError(source, ln, "n", "0.." + std::to_string(f.degree) + " (POTFIELD degree)",
                         "got " + std::to_string(n));
      if (m < 0 || m > n || m > f.order)
        throw InputError(source, ln, "m", "0..min(n, " + std::to_string(f.order) + ") (POTFIELD order)",
                         "got " + std::to_string(m));
      double c = 0, s = 0;
      if (!parseDouble(columns(l, 15, 38), c))
        throw InputError(source, ln, "C", "a number in columns 15-38", "got " + quoted(columns(l, 15, 38)));
      const std::string_view sfield = trim(columns(l, 39, 59));
      if (m > 0 || !sfield.empty()) {
        if (!parseDouble(sfield, s))
          throw InputError(source, ln, "S", "a number in columns 39-59", "got " + quoted(sfield));
      }
      if (m == 0) s = 0.0;
      const double k = normalised ? 1.0 : inverseNormalisation(n, m);
      checkCoefficient(source, ln, "C", c * k);
      checkCoefficient(source, ln, "S", s * k);
      f.c[GravityField::index(n, m)] = c * k;
      f.s[GravityField::index(n, m)] = s * k;
    } else if (trim(l) == "END") {
      if (!have_header) throw InputError(source, ln, "POTFIELD", "a POTFIELD line before END");
      ended = true;
    } else if (have_header && !trim(l).empty()) {
      throw InputError(source, ln, "record", "RECOEF or END after POTFIELD", "got " + quoted(l));
    }
  }
  if (!have_header) throw InputError(source, lines.size(), "POTFIELD", "a POTFIELD header line", "none found");
  if (!ended) throw InputError(source, lines.size(), "END", "an END line (is the file truncated?)");
  f.c[0] = 1.0;
  f.name = source;
  f.frame = FrameId::MoonPA;
  return f;
}

// ---- ICGEM .gfc ----------------------------------------------------------------------------

GravityField parseGfc(std::string_view text, const std::string& source) {
  const std::vector<std::string_view> lines = splitLines(text);
  std::size_t i = 0;
  double gm = 0, radius = 0;
  int max_degree = -1;
  bool have_gm = false, have_radius = false, normalised = true;
  std::string modelname, tide = "unknown";
  std::size_t head_end = 0;
  // Free text may precede begin_of_head (optional in ICGEM files); keys are read after it.
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const std::vector<std::string_view> w = splitWords(lines[k]);
    if (w.empty()) continue;
    if (w[0] == "begin_of_head") {
      i = k + 1;
      break;
    }
    if (w[0] == "end_of_head") break;
  }
  for (; i < lines.size(); ++i) {
    const std::vector<std::string_view> w = splitWords(lines[i]);
    if (w.empty()) continue;
    const std::size_t ln = i + 1;
    const std::string_view key = w[0];
    if (key == "end_of_head") {
      head_end = ln;
      ++i;
      break;
    }
    auto value = [&](const char* what) {
      if (w.size() < 2) throw InputError(source, ln, std::string(key), what, "the value is missing");
      return w[1];
    };
    if (key == "earth_gravity_constant" || key == "gravity_constant") {
      if (!parseDouble(value("a GM in (0, 1e21] m^3/s^2"), gm) || !plausibleGm(gm))
        throw InputError(source, ln, std::string(key), "a GM in (0, 1e21] m^3/s^2", "got " + quoted(w[1]));
      have_gm = true;
    } else if (key == "radius") {
      if (!parseDouble(value("a radius in [1, 1e9] m"), radius) || !plausibleRadius(radius))
        throw InputError(source, ln, "radius", "a radius in [1, 1e9] m", "got " + quoted(w[1]));
      have_radius = true;
    } else if (key == "max_degree") {
      if (!parseInt(value("an integer"), max_degree) || max_degree < 0 || max_degree > kMaxReadableDegree)
        throw InputError(source, ln, "max_degree", "an integer in 0.." + std::to_string(kMaxReadableDegree),
                         "got " + quoted(w[1]));
    } else if (key == "norm") {
      const std::string_view v = value("fully_normalized or unnormalized");
      if (v == "fully_normalized") normalised = true;
      else if (v == "unnormalized") normalised = false;
      else throw InputError(source, ln, "norm", "fully_normalized or unnormalized", "got " + quoted(v));
    } else if (key == "product_type") {
      if (value("gravity_field") != "gravity_field")
        throw InputError(source, ln, "product_type", "gravity_field", "got " + quoted(w[1]));
    } else if (key == "modelname") {
      modelname = std::string(value("a name"));
    } else if (key == "tide_system") {
      tide = std::string(value("a tide system"));
    }
    // Anything else in the header is free text or a key we do not need (errors, key, ...).
  }
  if (head_end == 0) throw InputError(source, lines.size(), "end_of_head", "an end_of_head line", "none found");
  if (!have_gm)
    throw InputError(source, head_end, "earth_gravity_constant", "a GM key (earth_gravity_constant or gravity_constant) in the header");
  if (!have_radius) throw InputError(source, head_end, "radius", "a radius key in the header");
  if (max_degree < 0) throw InputError(source, head_end, "max_degree", "a max_degree key in the header");
  GravityField f = GravityField::zeros(max_degree, max_degree, gm, radius);
  std::vector<bool> seen(f.c.size(), false);
  for (; i < lines.size(); ++i) {
    const std::vector<std::string_view> w = splitWords(lines[i]);
    if (w.empty()) continue;
    const std::size_t ln = i + 1;
    if (w[0] != "gfc") {
      throw InputError(source, ln, "key", "gfc (static coefficients only)", "got " + quoted(w[0]));
    }
    if (w.size() < 5) throw InputError(source, ln, w.size() < 3 ? "m" : (w.size() < 4 ? "C" : "S"),
                                       "gfc n m C S [sigma_C sigma_S]", "the line is truncated");
    int n = 0, m = 0;
    double c = 0, s = 0;
    if (!parseInt(w[1], n)) throw InputError(source, ln, "n", "an integer", "got " + quoted(w[1]));
    if (!parseInt(w[2], m)) throw InputError(source, ln, "m", "an integer", "got " + quoted(w[2]));
    if (n < 0 || n > max_degree)
      throw InputError(source, ln, "n", "0.." + std::to_string(max_degree) + " (max_degree)",
                       "got " + std::to_string(n));
    if (m < 0 || m > n) throw InputError(source, ln, "m", "0..n", "got " + std::to_string(m));
    if (!parseDouble(w[3], c)) throw InputError(source, ln, "C", "a number", "got " + quoted(w[3]));
    if (!parseDouble(w[4], s)) throw InputError(source, ln, "S", "a number", "got " + quoted(w[4]));
    for (std::size_t k = 5; k < w.size() && k < 7; ++k) {
      double sigma = 0;
      if (!parseDouble(w[k], sigma))
        throw InputError(source, ln, k == 5 ? "sigma_C" : "sigma_S", "a number", "got " + quoted(w[k]));
    }
    const std::size_t idx = GravityField::index(n, m);
    if (seen[idx])
      throw InputError(source, ln, "n m", "each (n, m) once", "(" + std::to_string(n) + ", " + std::to_string(m) + ") repeats");
    seen[idx] = true;
    const double k = normalised ? 1.0 : inverseNormalisation(n, m);
    checkCoefficient(source, ln, "C", c * k);
    checkCoefficient(source, ln, "S", s * k);
    f.c[idx] = c * k;
    f.s[idx] = m == 0 ? 0.0 : s * k;
  }
  f.c[0] = 1.0;
  f.name = modelname.empty() ? source : modelname + " (" + source + ")";
  f.tide_system = tide;
  f.frame = FrameId::MoonPA;
  return f;
}

// ---- headerless .grv -----------------------------------------------------------------------

GravityField parseGrv(std::string_view text, const std::string& source, double gm_m3ps2,
                      double radius_m) {
  if (!plausibleGm(gm_m3ps2))
    throw InputError(source, 0, "GM", "a GM in (0, 1e21] m^3/s^2 from the caller (the file has none)");
  if (!plausibleRadius(radius_m))
    throw InputError(source, 0, "radius", "a radius in [1, 1e9] m from the caller (the file has none)");
  struct Row { int n, m; double c, s; };
  std::vector<Row> rows;
  int nmax = 0;
  const std::vector<std::string_view> lines = splitLines(text);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::size_t ln = i + 1;
    const std::vector<std::string_view> w = splitWords(lines[i]);
    if (w.empty() || w[0].front() == '#') continue;
    if (w.size() < 4)
      throw InputError(source, ln, w.size() < 2 ? "m" : (w.size() < 3 ? "C" : "S"), "n m C S",
                       "the line is truncated");
    Row r{};
    if (!parseInt(w[0], r.n) || r.n < 0 || r.n > kMaxReadableDegree)
      throw InputError(source, ln, "n", "an integer in 0.." + std::to_string(kMaxReadableDegree), "got " + quoted(w[0]));
    if (!parseInt(w[1], r.m) || r.m < 0 || r.m > r.n)
      throw InputError(source, ln, "m", "an integer in 0..n", "got " + quoted(w[1]));
    if (!parseDouble(w[2], r.c)) throw InputError(source, ln, "C", "a number", "got " + quoted(w[2]));
    if (!parseDouble(w[3], r.s)) throw InputError(source, ln, "S", "a number", "got " + quoted(w[3]));
    checkCoefficient(source, ln, "C", r.c);
    checkCoefficient(source, ln, "S", r.s);
    nmax = std::max(nmax, r.n);
    rows.push_back(r);
  }
  if (rows.empty()) throw InputError(source, lines.size(), "n m C S", "at least one coefficient line");
  GravityField f = GravityField::zeros(nmax, nmax, gm_m3ps2, radius_m);
  for (const Row& r : rows) {
    f.c[GravityField::index(r.n, r.m)] = r.c;
    f.s[GravityField::index(r.n, r.m)] = r.m == 0 ? 0.0 : r.s;
  }
  f.c[0] = 1.0;  // the .grv files store 0 for C00
  f.name = source;
  f.frame = FrameId::MoonPA;
  return f;
}

GravityField readCofFile(const std::filesystem::path& file) {
  return parseCof(readWholeFile(file), file.string());
}
GravityField readGfcFile(const std::filesystem::path& file) {
  return parseGfc(readWholeFile(file), file.string());
}
GravityField readGrvFile(const std::filesystem::path& file, double gm_m3ps2, double radius_m) {
  return parseGrv(readWholeFile(file), file.string(), gm_m3ps2, radius_m);
}
GravityField readGravityFile(const std::filesystem::path& file) {
  const std::string ext = text::lower(file.extension().string());
  if (ext == ".cof") return readCofFile(file);
  if (ext == ".gfc") return readGfcFile(file);
  throw InputError(file.string(), 0, "file", "a .cof (GMAT) or .gfc (ICGEM) gravity file",
                   ext == ".grv" ? "a .grv has no GM or radius: use readGrvFile" : "got extension '" + ext + "'");
}

// ---- the built-in field ---------------------------------------------------------------------

namespace {
#include "data/gl0660b_default.inc"  // kDefaultGfcDegree, kDefaultGfcChunks (generated)
static_assert(kDefaultGfcDegree == kDefaultGravityDegree,
              "re-run scripts/fixtures/make_default_gravity.py --degree kDefaultGravityDegree");
}  // namespace

std::string defaultLunarGravityText() {
  std::string text;
  for (const char* chunk : kDefaultGfcChunks) text += chunk;
  return text;
}

GravityField defaultLunarGravity() {
  return parseGfc(defaultLunarGravityText(), "built-in GL0660B (src/orbit/data/GL0660B_deg" +
                                       std::to_string(kDefaultGravityDegree) + ".gfc)");
}

// ---- evaluation ------------------------------------------------------------------------------

SphericalHarmonics::SphericalHarmonics(GravityField field, double truncation_relative)
    : field_(std::move(field)), truncation_relative_(truncation_relative) {
  if (!(field_.gm_m3ps2 > 0) || !(field_.radius_m > 0) || field_.degree < 0 ||
      field_.order > field_.degree || field_.c.size() < GravityField::index(field_.degree, field_.degree) + 1 ||
      field_.s.size() != field_.c.size()) {
    throw InputError(field_.name, 0, "gravity field", "GM > 0, R > 0, 0 <= order <= degree and full coefficient arrays");
  }
  nmax_ = field_.degree + 1;
  const std::size_t size = GravityField::index(nmax_, nmax_) + 1;
  a_.assign(size, 0.0);
  b_.assign(size, 0.0);
  d_.assign(static_cast<std::size_t>(nmax_) + 1, 0.0);
  for (int m = 1; m <= nmax_; ++m) d_[m] = m == 1 ? std::sqrt(3.0) : std::sqrt((2.0 * m + 1.0) / (2.0 * m));
  for (int n = 1; n <= nmax_; ++n) {
    for (int m = 0; m < n; ++m) {
      const double N = n, M = m;
      a_[GravityField::index(n, m)] = std::sqrt((2 * N + 1) * (2 * N - 1) / ((N - M) * (N + M)));
      b_[GravityField::index(n, m)] =
          n >= 2 ? std::sqrt((2 * N + 1) * (N + M - 1) * (N - M - 1) / ((2 * N - 3) * (N + M) * (N - M))) : 0.0;
    }
  }
  const std::size_t asize = GravityField::index(field_.degree, field_.degree) + 1;
  kx0_.assign(asize, 0.0);
  std::vector<double> kp(asize, 0.0), km(asize, 0.0);  // only their products with C̄, S̄ are kept
  kz_.assign(asize, 0.0);
  for (int n = 0; n <= field_.degree; ++n) {
    const double N = n, q = (2 * N + 1) / (2 * N + 3);
    for (int m = 0; m <= n; ++m) {
      const double M = m;
      const std::size_t k = GravityField::index(n, m);
      kx0_[k] = std::sqrt((2 * N + 1) * (N + 1) * (N + 2) / (2 * (2 * N + 3)));
      kp[k] = 0.5 * std::sqrt(q * (N + M + 1) * (N + M + 2));
      km[k] = m == 0 ? 0.0 : 0.5 * std::sqrt((m == 1 ? 2.0 : 1.0) * q * (N - M + 1) * (N - M + 2));
      kz_[k] = std::sqrt(q * (N - M + 1) * (N + M + 1));
    }
  }
  tail_factor_.assign(static_cast<std::size_t>(field_.degree) + 1, 0.0);
  for (int n = 1; n <= field_.degree; ++n) {
    double mx = 0.0;
    for (int m = 0; m <= std::min(n, field_.order); ++m)
      mx = std::max({mx, std::abs(field_.c[GravityField::index(n, m)]), std::abs(field_.s[GravityField::index(n, m)])});
    tail_factor_[n] = (n + 1.0) * (n + 1.0) * std::sqrt(2.0 * n + 1.0) * mx;
  }
  // The factors times the coefficients, once (the field does not change).
  for (auto* v : {&kpc_, &kps_, &kmc_, &kms_, &kzc_, &kzs_}) v->assign(asize, 0.0);
  for (std::size_t k = 0; k < asize; ++k) {
    kpc_[k] = kp[k] * field_.c[k];
    kps_[k] = kp[k] * field_.s[k];
    kmc_[k] = km[k] * field_.c[k];
    kms_[k] = km[k] * field_.s[k];
    kzc_[k] = kz_[k] * field_.c[k];
    kzs_[k] = kz_[k] * field_.s[k];
  }
}

void SphericalHarmonics::fillVW(const Eigen::Vector3d& r, int nmax, double* __restrict V, double* __restrict W) const {
  // Row by row (degree n outer, order m inner): the elements of a row are independent, so the
  // inner loop runs at the machine's throughput instead of along one column's dependency
  // chain. Each element is the same expression as the column form (M&G eq. 3.29-3.31,
  // normalised), so the values are bit for bit those of the column recursion.
  const double R = field_.radius_m;
  const double r2 = r.squaredNorm();
  const double rho = R * R / r2;
  const double x0 = r.x() * R / r2, y0 = r.y() * R / r2, z0 = r.z() * R / r2;
  const int mmax = std::min(nmax, field_.order + 1);
  V[0] = R / std::sqrt(r2);
  W[0] = 0.0;
  const double* __restrict a = a_.data();
  const double* __restrict b = b_.data();
  for (int n = 1; n <= nmax; ++n) {
    const std::size_t k = GravityField::index(n, 0), k1 = GravityField::index(n - 1, 0);
    // m <= n - 2: two rows back exist.
    if (n >= 2) {
      const std::size_t k2 = GravityField::index(n - 2, 0);
      const int mend = std::min(n - 2, mmax);
      for (int m = 0; m <= mend; ++m) {
        V[k + m] = a[k + m] * z0 * V[k1 + m] - b[k + m] * rho * V[k2 + m];
        W[k + m] = a[k + m] * z0 * W[k1 + m] - b[k + m] * rho * W[k2 + m];
      }
    }
    if (n - 1 <= mmax) {  // m = n - 1: the first step of column m (nothing two rows back)
      const int m = n - 1;
      V[k + m] = a[k + m] * z0 * V[k1 + m];
      W[k + m] = a[k + m] * z0 * W[k1 + m];
    }
    if (n <= mmax) {  // sectoral, from (n-1, n-1)
      const std::size_t kp = k1 + static_cast<std::size_t>(n - 1);
      V[k + n] = d_[n] * (x0 * V[kp] - y0 * W[kp]);
      W[k + n] = d_[n] * (x0 * W[kp] + y0 * V[kp]);
    }
  }
}

namespace {
struct Scratch {
  std::vector<double> V, W;
};
Scratch& scratch(std::size_t size) {
  thread_local Scratch s;
  if (s.V.size() < size) {
    s.V.assign(size, 0.0);
    s.W.assign(size, 0.0);
  }
  return s;
}
}  // namespace

int SphericalHarmonics::effectiveDegree(double r_m) const {
  if (!(truncation_relative_ > 0.0)) return field_.degree;
  const double rho = field_.radius_m / r_m;
  double p = std::pow(rho, field_.degree), tail = 0.0;  // rho^n, from the top degree down
  for (int n = field_.degree; n >= 1; --n) {
    tail += tail_factor_[n] * p;
    if (tail >= truncation_relative_) return n;
    p /= rho;
  }
  return 0;
}

Eigen::Vector3d SphericalHarmonics::acceleration(const Eigen::Vector3d& r_B_m) const {
  Scratch& sc = scratch(GravityField::index(nmax_, nmax_) + 1);
  double* V = sc.V.data();
  double* W = sc.W.data();
  const int N = effectiveDegree(r_B_m.norm());
  fillVW(r_B_m, N + 1, V, W);
  double ax = 0, ay = 0, az = 0;
  const double* C = field_.c.data();
  const double* S = field_.s.data();
  // M&G eq 3.33 in normalised form, with the factors premultiplied by C̄, S̄. Degrees from the
  // highest down (small terms first); within a degree the orders m >= 1 are one vectorised sum
  // (its order of summation is the only change from a plain loop: rounding level).
  for (int n = N; n >= 0; --n) {
    const int mmax = std::min(n, field_.order);
    const std::size_t k = GravityField::index(n, 0), up = GravityField::index(n + 1, 0);
    double sx = 0, sy = 0, sz = 0;
    if (mmax >= 1) {
      // Orders 1..mmax as contiguous arrays (Eigen's packet reductions): the terms of row n use
      // row n+1 at orders m-1, m, m+1.
      using A = Eigen::Map<const Eigen::ArrayXd>;
      const Eigen::Index L = mmax;
      const std::size_t k1 = k + 1;
      const A vm(V + up, L), v0(V + up + 1, L), vp(V + up + 2, L);
      const A wm(W + up, L), w0(W + up + 1, L), wp(W + up + 2, L);
      const A kpc(kpc_.data() + k1, L), kps(kps_.data() + k1, L), kmc(kmc_.data() + k1, L), kms(kms_.data() + k1, L);
      const A kzc(kzc_.data() + k1, L), kzs(kzs_.data() + k1, L);
      sx = (kmc * vm + kms * wm - kpc * vp - kps * wp).sum();
      sy = (kms * vm - kmc * wm + kps * vp - kpc * wp).sum();
      sz = -(kzc * v0 + kzs * w0).sum();
    }
    // m = 0 (S̄n0 = 0 by definition, kept as in the general term)
    const double c0 = C[k], s0 = S[k];
    ax += sx - kx0_[k] * c0 * V[up + 1];
    ay += sy - kx0_[k] * c0 * W[up + 1];
    az += sz + kz_[k] * (-c0 * V[up] - s0 * W[up]);
  }
  const double g = field_.gm_m3ps2 / (field_.radius_m * field_.radius_m);
  return {g * ax, g * ay, g * az};
}

double SphericalHarmonics::potential(const Eigen::Vector3d& r_B_m) const {
  Scratch& sc = scratch(GravityField::index(nmax_, nmax_) + 1);
  double* V = sc.V.data();
  double* W = sc.W.data();
  fillVW(r_B_m, field_.degree, V, W);
  double u = 0;
  for (int n = field_.degree; n >= 0; --n) {
    for (int m = std::min(n, field_.order); m >= 0; --m) {
      const std::size_t k = GravityField::index(n, m);
      u += field_.c[k] * V[k] + field_.s[k] * W[k];
    }
  }
  return field_.gm_m3ps2 / field_.radius_m * u;
}

}  // namespace lnss::orbit
