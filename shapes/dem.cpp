#include "lnss/shapes/dem.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstdio>
#include <charconv>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <numbers>

#include "lnss/core/error.hpp"
#include "lnss/core/text.hpp"

namespace lnss::shapes {
namespace {

using text::trim;

std::string unquote(std::string_view v) {
  v = trim(v);
  if (v.size() >= 2 && (v.front() == '"' || v.front() == '\'') && v.back() == v.front()) {
    v = v.substr(1, v.size() - 2);
  }
  return std::string(trim(v));
}

//! A number from a label value ("1737400.", "0.5", "4 <pix/deg>"); nullopt-like via bool.
bool parseNumber(std::string_view v, double& out) {
  v = trim(v);
  const std::size_t unit = v.find('<');
  if (unit != std::string_view::npos) v = trim(v.substr(0, unit));
  if (v.empty()) return false;
  if (v.front() == '+') v.remove_prefix(1);
  const auto r = std::from_chars(v.data(), v.data() + v.size(), out);
  return r.ec == std::errc() && r.ptr == v.data() + v.size() && std::isfinite(out);
}

//! A number and its unit ("20 <METERS/PIXEL>" -> 20, "METERS/PIXEL"); false if not a number.
bool parseQuantity(std::string_view v, double& out, std::string& unit) {
  v = trim(v);
  unit.clear();
  if (const std::size_t u = v.find('<'); u != std::string_view::npos) {
    const std::size_t close = v.find('>', u);
    std::string_view inner = v.substr(u + 1, close == std::string_view::npos ? std::string_view::npos : close - u - 1);
    for (char c : inner) unit.push_back(static_cast<char>(std::toupper(static_cast<unsigned char>(c))));
  }
  return parseNumber(v, out);
}

std::string upper(std::string_view v) {
  std::string r;
  for (char c : v) r.push_back(static_cast<char>(std::toupper(static_cast<unsigned char>(c))));
  return r;
}

constexpr double kPi = std::numbers::pi;

}  // namespace

const std::string* Pds3Label::find(std::string_view key, std::string_view object) const {
  for (const Entry& e : entries) {
    if (e.key != key) continue;
    if (object.empty()) return &e.value;
    const std::size_t slash = e.object.rfind('/');
    const std::string_view last =
        slash == std::string::npos ? std::string_view(e.object)
                                   : std::string_view(e.object).substr(slash + 1);
    if (last == object) return &e.value;
  }
  return nullptr;
}

Pds3Label parsePds3Label(std::string_view text, const std::string& file_name) {
  Pds3Label label;
  std::vector<std::string> objects;
  std::size_t pos = 0, line_no = 0;
  bool in_comment = false;
  auto nextLine = [&](std::string& out) {
    if (pos >= text.size()) return false;
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    out.assign(text.substr(pos, end - pos));
    pos = end + 1;
    ++line_no;
    return true;
  };
  auto stripComments = [&](std::string& s) {
    std::string r;
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (in_comment) {
        if (s.compare(i, 2, "*/") == 0) {
          in_comment = false;
          ++i;
        }
      } else if (s.compare(i, 2, "/*") == 0) {
        in_comment = true;
        ++i;
      } else {
        r.push_back(s[i]);
      }
    }
    s = std::move(r);
  };
  std::string raw;
  while (nextLine(raw)) {
    stripComments(raw);
    std::string_view l = trim(raw);
    if (l.empty()) continue;
    if (l == "END") break;
    const std::size_t eq = l.find('=');
    if (eq == std::string_view::npos) {
      throw InputError(file_name, line_no, "statement", "KEY = VALUE", "got '" + std::string(l) + "'");
    }
    std::string key(trim(l.substr(0, eq)));
    std::string value(trim(l.substr(eq + 1)));
    if (key.empty()) throw InputError(file_name, line_no, "statement", "a keyword before '='");
    const std::size_t start_line = line_no;
    // Continuation: an open quote or brace runs on to the line that closes it.
    auto open = [&](const std::string& v) {
      const auto quotes = std::count(v.begin(), v.end(), '"');
      const auto braces = std::count(v.begin(), v.end(), '{') - std::count(v.begin(), v.end(), '}');
      const auto parens = std::count(v.begin(), v.end(), '(') - std::count(v.begin(), v.end(), ')');
      return quotes % 2 == 1 || braces > 0 || parens > 0;
    };
    while (open(value)) {
      std::string more;
      if (!nextLine(more)) {
        throw InputError(file_name, start_line, key, "a closing quote, brace or parenthesis",
                         "the label ends inside the value");
      }
      value += "\n" + more;
    }
    if (key == "OBJECT") {
      objects.push_back(unquote(value));
      continue;
    }
    if (key == "END_OBJECT") {
      if (objects.empty()) throw InputError(file_name, line_no, "END_OBJECT", "a matching OBJECT");
      objects.pop_back();
      continue;
    }
    std::string path;
    for (const std::string& o : objects) path += (path.empty() ? "" : "/") + o;
    label.entries.push_back({std::move(path), std::move(key), std::move(value)});
  }
  return label;
}

DemLayout demLayout(const Pds3Label& label, const std::string& file_name) {
  auto numberIn = [&](const char* key, const char* object, bool required, double fallback, std::string* unit) {
    const std::string* v = label.find(key, object);
    if (v == nullptr) {
      if (required) {
        throw InputError(file_name, 0, key, std::string("a value in the ") + object + " object", "missing");
      }
      if (unit != nullptr) unit->clear();
      return fallback;
    }
    double x = 0.0;
    std::string u;
    if (!parseQuantity(*v, x, u)) throw InputError(file_name, 0, key, "a finite number", "got '" + *v + "'");
    if (unit != nullptr) *unit = u;
    return x;
  };
  auto number = [&](const char* key, bool required, double fallback) {
    return numberIn(key, "IMAGE", required, fallback, nullptr);
  };
  auto count = [&](const char* key) {
    const double x = number(key, true, 0.0);
    if (!(x >= 1.0 && x <= 1e6) || x != std::floor(x)) {
      throw InputError(file_name, 0, key, "an integer in 1..1000000", "got " + std::to_string(x));
    }
    return static_cast<int>(x);
  };
  DemLayout d;
  d.lines = count("LINES");
  d.samples = count("LINE_SAMPLES");
  const double bits = number("SAMPLE_BITS", true, 0.0);
  if (bits != 16.0 && bits != 32.0) {
    throw InputError(file_name, 0, "SAMPLE_BITS", "16 (integers) or 32 (PC_REAL / IEEE_REAL)", "got " + std::to_string(bits));
  }
  d.sample_bits = static_cast<int>(bits);
  const std::string* type = label.find("SAMPLE_TYPE", "IMAGE");
  const char* expected_type = d.sample_bits == 16 ? "LSB_INTEGER or MSB_INTEGER (16 bits)" : "PC_REAL or IEEE_REAL (32 bits)";
  if (type == nullptr) throw InputError(file_name, 0, "SAMPLE_TYPE", expected_type, "missing");
  const std::string t = unquote(*type);
  if (d.sample_bits == 16 && (t == "LSB_INTEGER" || t == "PC_INTEGER")) {
    d.little_endian = true;
  } else if (d.sample_bits == 16 && (t == "MSB_INTEGER" || t == "INTEGER" || t == "SUN_INTEGER")) {
    d.little_endian = false;
  } else if (d.sample_bits == 32 && t == "PC_REAL") {
    d.real = true;
    d.little_endian = true;
  } else if (d.sample_bits == 32 && (t == "IEEE_REAL" || t == "REAL" || t == "SUN_REAL")) {
    d.real = true;
    d.little_endian = false;
  } else {
    throw InputError(file_name, 0, "SAMPLE_TYPE", expected_type, "got '" + t + "'");
  }
  // Heights in the IMAGE object's UNIT: the LOLA float products are km above 1737.4 km.
  double unit_m = 1.0;
  if (const std::string* u = label.find("UNIT", "IMAGE")) {
    const std::string uu = upper(unquote(*u));
    if (uu == "KILOMETER" || uu == "KILOMETERS" || uu == "KM") {
      unit_m = 1000.0;
    } else if (!(uu == "METER" || uu == "METERS" || uu == "M")) {
      throw InputError(file_name, 0, "UNIT", "METER or KILOMETER", "got '" + unquote(*u) + "'");
    }
  }
  d.scale_m = number("SCALING_FACTOR", false, 1.0) * unit_m;
  d.offset_m = number("OFFSET", false, 0.0) * unit_m;
  if (d.scale_m == 0.0) throw InputError(file_name, 0, "SCALING_FACTOR", "a non-zero number");
  if (const std::string* img = label.find("^IMAGE")) {
    if (trim(*img).starts_with("(") || trim(*img).find_first_of("0123456789") == 0) {
      throw InputError(file_name, 0, "^IMAGE", "a plain image file name",
                       "got '" + *img + "' (attached labels and record offsets are not supported)");
    }
    d.image_file = unquote(*img);
  }
  // The projection, from IMAGE_MAP_PROJECTION (absent: a global simple cylindrical grid).
  constexpr const char* kMap = "IMAGE_MAP_PROJECTION";
  const std::string* type_v = label.find("MAP_PROJECTION_TYPE", kMap);
  const std::string ptype = type_v == nullptr ? "SIMPLE CYLINDRICAL" : upper(unquote(*type_v));
  if (ptype == "SIMPLE CYLINDRICAL" || ptype == "SIMPLE_CYLINDRICAL" || ptype == "EQUIRECTANGULAR") {
    d.projection = DemProjection::SimpleCylindrical;
    // This reader's cylindrical grids cover the whole body; a regional grid would be misplaced.
    const double max_lat = numberIn("MAXIMUM_LATITUDE", kMap, false, 90.0, nullptr);
    const double min_lat = numberIn("MINIMUM_LATITUDE", kMap, false, -90.0, nullptr);
    if (max_lat != 90.0 || min_lat != -90.0) {
      throw InputError(file_name, 0, max_lat != 90.0 ? "MAXIMUM_LATITUDE" : "MINIMUM_LATITUDE",
                       "a global simple cylindrical grid (latitudes -90..90)",
                       "got " + std::to_string(min_lat) + ".." + std::to_string(max_lat));
    }
  } else if (ptype == "POLAR STEREOGRAPHIC" || ptype == "POLAR_STEREOGRAPHIC" || ptype == "STEREOGRAPHIC") {
    d.projection = DemProjection::PolarStereographic;
    PolarProjection& p = d.polar;
    const double clat = numberIn("CENTER_LATITUDE", kMap, true, 0.0, nullptr);
    if (std::fabs(std::fabs(clat) - 90.0) > 1e-9) {
      throw InputError(file_name, 0, "CENTER_LATITUDE", "-90 or 90 (a polar aspect)", "got " + std::to_string(clat));
    }
    p.south = clat < 0.0;
    p.center_lon_rad = numberIn("CENTER_LONGITUDE", kMap, false, 0.0, nullptr) * kPi / 180.0;
    const double rot = numberIn("MAP_PROJECTION_ROTATION", kMap, false, 0.0, nullptr);
    if (rot != 0.0) throw InputError(file_name, 0, "MAP_PROJECTION_ROTATION", "0", "got " + std::to_string(rot));
    std::string u;
    // PDS3 default units: A_AXIS_RADIUS in km, MAP_SCALE in km/pixel.
    const double r = numberIn("A_AXIS_RADIUS", kMap, true, 0.0, &u);
    p.sphere_radius_m = r * (u.empty() || u.starts_with("KM") || u.starts_with("KILOMETER") ? 1000.0 : 1.0);
    if (!(p.sphere_radius_m > 0.0)) throw InputError(file_name, 0, "A_AXIS_RADIUS", "a positive radius");
    const double sc = numberIn("MAP_SCALE", kMap, true, 0.0, &u);
    if (!(u.empty() || u.starts_with("KM") || u.starts_with("KILOMETER") || u.starts_with("M"))) {
      throw InputError(file_name, 0, "MAP_SCALE", "a scale in <KM/PIXEL> or <METERS/PIXEL>", "got unit <" + u + ">");
    }
    p.map_scale_m = sc * (u.empty() || u.starts_with("K") ? 1000.0 : 1.0);
    if (!(p.map_scale_m > 0.0)) throw InputError(file_name, 0, "MAP_SCALE", "a positive scale");
    p.line_offset = numberIn("LINE_PROJECTION_OFFSET", kMap, true, 0.0, nullptr);
    p.sample_offset = numberIn("SAMPLE_PROJECTION_OFFSET", kMap, true, 0.0, nullptr);
    if (!(p.line_offset >= 0.0 && p.line_offset <= d.lines - 1.0 && p.sample_offset >= 0.0 &&
          p.sample_offset <= d.samples - 1.0)) {
      throw InputError(file_name, 0, "LINE_PROJECTION_OFFSET", "the pole inside the image (0-based offsets within LINES, LINE_SAMPLES)",
                       "got " + std::to_string(p.line_offset) + ", " + std::to_string(p.sample_offset));
    }
  } else {
    throw InputError(file_name, 0, "MAP_PROJECTION_TYPE", "SIMPLE CYLINDRICAL or POLAR STEREOGRAPHIC", "got '" + ptype + "'");
  }
  return d;
}

double Dem::height_m(int line, int sample) const {
  return heights_m[static_cast<std::size_t>(line) * samples + sample];
}
double Dem::radius_m(int line, int sample) const { return height_m(line, sample) + offset_m; }

std::pair<double, double> Dem::capPixel(double lat_rad, double lon_rad) const {
  // Snyder (1987) eq. 21-33 with k0 = 1 on the sphere: rho = 2R tan(45° - |lat|/2).
  const double rho_px = 2.0 * polar.sphere_radius_m * std::tan(kPi / 4.0 - 0.5 * (polar.south ? -lat_rad : lat_rad)) /
                        polar.map_scale_m;
  const double dl = lon_rad - polar.center_lon_rad;
  return {polar.line_offset + (polar.south ? -1.0 : 1.0) * rho_px * std::cos(dl),
          polar.sample_offset + rho_px * std::sin(dl)};
}

bool Dem::covers(double lat_rad, double lon_rad) const {
  if (projection == DemProjection::SimpleCylindrical) return true;
  if ((polar.south && lat_rad > 0.0) || (!polar.south && lat_rad < 0.0)) return false;
  const auto [line, sample] = capPixel(lat_rad, lon_rad);
  return inImage(line, sample);
}

bool Dem::inImage(double line, double sample) const {
  constexpr double kEps = 1e-9;  // [px] round-off of the projection at the image's edge
  return line >= -kEps && line <= lines - 1.0 + kEps && sample >= -kEps && sample <= samples - 1.0 + kEps;
}

double Dem::capEdgeLatitude_rad() const {
  if (projection == DemProjection::SimpleCylindrical) return 0.0;
  const double inscribed_px = std::min({polar.line_offset, lines - 1.0 - polar.line_offset, polar.sample_offset,
                                        samples - 1.0 - polar.sample_offset});
  return kPi / 2.0 - 2.0 * std::atan(0.5 * inscribed_px * polar.map_scale_m / polar.sphere_radius_m);
}

double Dem::radiusAtPixel_m(double line, double sample, bool wrap) const {
  // Bilinear between pixel centres at integers; `line` within [0, lines - 1].
  const int l0 = std::min(static_cast<int>(std::floor(line)), lines - 1);
  const int l1 = std::min(l0 + 1, lines - 1);
  const double fy = line - l0;
  const double xf = std::floor(sample);
  const double fx = sample - xf;
  int s0 = 0, s1 = 0;
  if (wrap) {
    s0 = ((static_cast<int>(xf) % samples) + samples) % samples;
    s1 = (s0 + 1) % samples;
  } else {
    s0 = std::min(static_cast<int>(xf), samples - 1);
    s1 = std::min(s0 + 1, samples - 1);
  }
  const double top = (1 - fx) * radius_m(l0, s0) + fx * radius_m(l0, s1);
  const double bot = (1 - fx) * radius_m(l1, s0) + fx * radius_m(l1, s1);
  return (1 - fy) * top + fy * bot;
}

double Dem::radiusAt_m(double lat_rad, double lon_rad) const {
  if (projection == DemProjection::PolarStereographic) {
    const auto [line, sample] = capPixel(lat_rad, lon_rad);
    return radiusAtPixel_m(std::clamp(line, 0.0, lines - 1.0), std::clamp(sample, 0.0, samples - 1.0), false);
  }
  const double y = std::clamp((kPi / 2.0 - lat_rad) / kPi * lines - 0.5, 0.0, static_cast<double>(lines - 1));
  double lon = std::fmod(lon_rad, 2.0 * kPi);
  if (lon < 0.0) lon += 2.0 * kPi;
  return radiusAtPixel_m(y, lon / (2.0 * kPi) * samples - 0.5, true);
}

std::optional<double> Dem::capRadiusAt_m(double lat_rad, double lon_rad) const {
  if (projection != DemProjection::PolarStereographic || (polar.south && lat_rad > 0.0) || (!polar.south && lat_rad < 0.0))
    return std::nullopt;
  const auto [line, sample] = capPixel(lat_rad, lon_rad);
  if (!inImage(line, sample)) return std::nullopt;
  return radiusAtPixel_m(std::clamp(line, 0.0, lines - 1.0), std::clamp(sample, 0.0, samples - 1.0), false);
}

double Dem::minHeight_m() const {
  return heights_m.empty() ? 0.0 : *std::min_element(heights_m.begin(), heights_m.end());
}
double Dem::maxHeight_m() const {
  return heights_m.empty() ? 0.0 : *std::max_element(heights_m.begin(), heights_m.end());
}

bool DemCoverage::covers(double lat_rad) const {
  if (global) return true;
  for (const Cap& c : caps) {
    if (c.south ? lat_rad <= -c.edge_lat_rad : lat_rad >= c.edge_lat_rad) return true;
  }
  return false;
}

std::string DemCoverage::describe() const {
  std::string r;
  if (global) r = "a global grid";
  for (const Cap& c : caps) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s (lat %s %.4f°)", c.name.c_str(), c.south ? "<=" : ">=",
                  (c.south ? -1.0 : 1.0) * c.edge_lat_rad * 180.0 / kPi);
    r += (r.empty() ? "" : ", ") + std::string(buf);
  }
  return r.empty() ? "nothing" : r;
}

DemSurface DemSurface::of(std::vector<Dem> dems) {
  DemSurface s;
  bool south = false, north = false, global = false;
  for (Dem& d : dems) {
    if (d.projection == DemProjection::SimpleCylindrical) {
      if (global) throw InputError(d.name, 0, "moon_dem", "at most one global (simple cylindrical) grid");
      global = true;
    } else {
      bool& pole = d.polar.south ? south : north;
      if (pole) throw InputError(d.name, 0, "moon_dem", std::string("at most one ") + (d.polar.south ? "south" : "north") + " polar cap");
      pole = true;
    }
    if (d.frame != dems.front().frame) throw InputError(d.name, 0, "frame", "every grid in the same body-fixed frame");
  }
  std::stable_partition(dems.begin(), dems.end(), [](const Dem& d) { return d.projection == DemProjection::SimpleCylindrical; });
  if (dems.empty()) throw InputError("moon_dem", 0, "moon_dem", "at least one DEM");
  s.sphere_radius_m = dems.front().offset_m;
  s.dems = std::move(dems);
  return s;
}

const Dem* DemSurface::global() const {
  return !dems.empty() && dems.front().projection == DemProjection::SimpleCylindrical ? &dems.front() : nullptr;
}

double DemSurface::radiusAt_m(double lat_rad, double lon_rad) const {
  for (const Dem& d : dems) {
    if (const std::optional<double> r = d.capRadiusAt_m(lat_rad, lon_rad)) return *r;  // one projection per cap
  }
  const Dem* g = global();
  return g != nullptr ? g->radiusAt_m(lat_rad, lon_rad) : sphere_radius_m;
}

DemCoverage DemSurface::coverage() const {
  DemCoverage c;
  c.global = global() != nullptr;
  for (const Dem& d : dems) {
    if (d.projection == DemProjection::PolarStereographic) c.caps.push_back({d.polar.south, d.capEdgeLatitude_rad(), d.name});
  }
  return c;
}

std::string DemSurface::name() const {
  std::string n;
  for (const Dem& d : dems) n += (n.empty() ? "" : " + ") + d.name;
  if (global() == nullptr) {
    char buf[48];
    std::snprintf(buf, sizeof buf, " over a %.3f km sphere", sphere_radius_m / 1000.0);
    n += buf;
  }
  return n;
}

Dem readPds3Dem(const std::filesystem::path& label_path, const std::filesystem::path& image,
                FrameId frame) {
  const std::string lname = label_path.string();
  std::ifstream lf(label_path, std::ios::binary);
  if (!lf) throw InputError(lname, 0, "file", "a readable PDS3 label");
  std::string text((std::istreambuf_iterator<char>(lf)), std::istreambuf_iterator<char>());
  const DemLayout layout = demLayout(parsePds3Label(text, lname), lname);
  std::filesystem::path img = image;
  if (img.empty()) {
    if (layout.image_file.empty()) throw InputError(lname, 0, "^IMAGE", "the image file name");
    img = label_path.parent_path() / layout.image_file;
  }
  const std::string iname = img.string();
  std::ifstream in(img, std::ios::binary);
  if (!in) throw InputError(iname, 0, "file", "a readable image (named by ^IMAGE in " + lname + ")");
  in.seekg(0, std::ios::end);
  const auto size = static_cast<std::uint64_t>(in.tellg());
  in.seekg(0);
  const std::uint64_t bytes_per = static_cast<std::uint64_t>(layout.sample_bits / 8);
  const std::uint64_t expected = std::uint64_t(layout.lines) * std::uint64_t(layout.samples) * bytes_per;
  if (size != expected) {
    throw InputError(iname, 0, "LINES x LINE_SAMPLES x SAMPLE_BITS/8",
                     std::to_string(expected) + " bytes (" + std::to_string(layout.lines) + " x " +
                         std::to_string(layout.samples) + " x " + std::to_string(bytes_per) + ", from " + lname + ")",
                     "the file has " + std::to_string(size) + " bytes" +
                         (size < expected ? " (truncated)" : " (extra bytes)"));
  }
  std::vector<unsigned char> bytes(expected);
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(expected));
  if (!in) throw InputError(iname, 0, "file", std::to_string(expected) + " readable bytes");
  Dem d;
  d.name = img.filename().string();
  d.frame = frame;
  d.lines = layout.lines;
  d.samples = layout.samples;
  d.offset_m = layout.offset_m;
  d.projection = layout.projection;
  d.polar = layout.polar;
  d.heights_m.resize(expected / bytes_per);
  constexpr bool kHostLittle = std::endian::native == std::endian::little;
  for (std::size_t i = 0; i < d.heights_m.size(); ++i) {
    const unsigned char* b = bytes.data() + i * bytes_per;
    double v = 0.0;
    if (layout.real) {
      std::array<unsigned char, 4> w{b[0], b[1], b[2], b[3]};
      if (layout.little_endian != kHostLittle) std::reverse(w.begin(), w.end());
      float f = 0.0f;
      std::memcpy(&f, w.data(), 4);
      if (!std::isfinite(f)) {
        throw InputError(iname, 0, "pixel (" + std::to_string(i / layout.samples) + ", " + std::to_string(i % layout.samples) + ")",
                         "a finite height", "got a NaN or infinity");
      }
      v = f;
    } else {
      const unsigned lo = layout.little_endian ? b[0] : b[1];
      const unsigned hi = layout.little_endian ? b[1] : b[0];
      v = static_cast<std::int16_t>(static_cast<std::uint16_t>(lo | (hi << 8)));
    }
    d.heights_m[i] = static_cast<float>(v * layout.scale_m);
  }
  return d;
}

namespace {

//! Closed mesh of latitude rings (north to south, poles excluded) of `columns` vertices each at
//! radius(lat, lon), one vertex per pole, fans at the poles, quads split in two, the last column
//! joined to the first: closed and outward by construction.
template <class Radius>
TriangleMesh ringMesh(const std::vector<double>& ring_lats, int columns, double north_r, double south_r,
                      const Radius& radius, FrameId frame, std::string name) {
  TriangleMesh m;
  m.frame = frame;
  m.name = std::move(name);
  const int rings = static_cast<int>(ring_lats.size()) + 1;
  m.vertices_m.reserve(ring_lats.size() * columns + 2);
  m.vertices_m.emplace_back(0.0, 0.0, north_r);  // 0: north pole
  for (double lat : ring_lats) {
    for (int j = 0; j < columns; ++j) {
      const double lon = 2.0 * kPi * j / columns;
      const double r = radius(lat, lon);
      m.vertices_m.emplace_back(r * std::cos(lat) * std::cos(lon), r * std::cos(lat) * std::sin(lon),
                                r * std::sin(lat));
    }
  }
  const auto south = static_cast<std::uint32_t>(m.vertices_m.size());
  m.vertices_m.emplace_back(0.0, 0.0, -south_r);
  auto at = [&](int ring, int col) {  // ring 1..rings-1
    return static_cast<std::uint32_t>(1 + (ring - 1) * columns + (col % columns));
  };
  m.triangles.reserve(static_cast<std::size_t>(2) * columns * (rings - 1));
  for (int j = 0; j < columns; ++j) {
    // Counter-clockwise seen from outside: east is +lon, north is up.
    m.triangles.push_back({0, at(1, j), at(1, j + 1)});
    for (int i = 1; i + 1 < rings; ++i) {
      m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
    m.triangles.push_back({south, at(rings - 1, j + 1), at(rings - 1, j)});
  }
  return m;
}

double polarRowMean(const Dem& dem, int line) {
  double s = 0.0;
  for (int k = 0; k < dem.samples; ++k) s += dem.radius_m(line, k);
  return s / dem.samples;
}

constexpr int kMaxColumns = 200000;

}  // namespace

TriangleMesh demToMeshGrid(const Dem& dem, int rings, int columns, FrameId frame) {
  if (dem.projection != DemProjection::SimpleCylindrical) {
    throw InputError(dem.name, 0, "MAP_PROJECTION_TYPE", "a global simple cylindrical grid (a polar cap is meshed by surfaceToMesh)");
  }
  if (dem.lines < 2 || dem.samples < 3 || dem.heights_m.size() != std::size_t(dem.lines) * dem.samples) {
    throw InputError(dem.name, 0, "DEM", "a grid of at least 2 x 3 pixels");
  }
  if (rings < 2 || columns < 3 || rings > 100000 || columns > kMaxColumns) {
    throw InputError(dem.name, 0, "rings/columns", "rings >= 2 and columns >= 3",
                     "got " + std::to_string(rings) + " x " + std::to_string(columns));
  }
  std::vector<double> lats;
  for (int i = 1; i < rings; ++i) lats.push_back(kPi / 2.0 - kPi * i / rings);
  return ringMesh(lats, columns, polarRowMean(dem, 0), polarRowMean(dem, dem.lines - 1),
                  [&](double lat, double lon) { return dem.radiusAt_m(lat, lon); }, frame,
                  dem.name + " mesh " + std::to_string(rings) + "x" + std::to_string(columns));
}

TriangleMesh demToMesh(const Dem& dem, int decimation, FrameId frame) {
  if (decimation < 1) {
    throw InputError(dem.name, 0, "decimation", "an integer >= 1", "got " + std::to_string(decimation));
  }
  return demToMeshGrid(dem, std::max(2, dem.lines / decimation), std::max(3, dem.samples / decimation),
                       frame);
}

TriangleMesh surfaceToMesh(const DemSurface& surface, int decimation, FrameId frame) {
  const std::string name = surface.name();
  if (decimation < 1) throw InputError(name, 0, "decimation", "an integer >= 1", "got " + std::to_string(decimation));
  const Dem* g = surface.global();
  if (g != nullptr && surface.dems.size() == 1) return demToMesh(*g, decimation, frame);
  // Outside the caps: the global grid's rings and columns, or 1° on the sphere.
  int rings = 180, columns = 360;
  if (g != nullptr) {
    rings = std::max(2, g->lines / decimation);
    columns = std::max(3, g->samples / decimation);
  }
  std::vector<double> base;
  for (int i = 1; i < rings; ++i) base.push_back(kPi / 2.0 - kPi * i / rings);
  double north_r = g != nullptr ? polarRowMean(*g, 0) : surface.sphere_radius_m;
  double south_r = g != nullptr ? polarRowMean(*g, g->lines - 1) : surface.sphere_radius_m;
  std::vector<double> cap_lats;
  for (const Dem& d : surface.dems) {
    if (d.projection != DemProjection::PolarStereographic) continue;
    // Rings every decimation·MAP_SCALE in rho out to the inscribed circle; base rings beyond go.
    const double spacing_m = decimation * d.polar.map_scale_m, two_r = 2.0 * d.polar.sphere_radius_m;
    const double edge = d.capEdgeLatitude_rad();
    const double rho_edge_m = two_r * std::tan(kPi / 4.0 - edge / 2.0);
    const int k_max = static_cast<int>(std::floor(rho_edge_m / spacing_m));
    if (k_max < 1) throw InputError(d.name, 0, "decimation", "a spacing smaller than the cap", "got " + std::to_string(decimation));
    const double sign = d.polar.south ? -1.0 : 1.0;
    const double outer = kPi / 2.0 - 2.0 * std::atan(k_max * spacing_m / two_r);  // |lat| of the last cap ring
    std::erase_if(base, [&](double lat) { return sign * lat >= outer - 1e-12; });
    for (int k = 1; k <= k_max; ++k) cap_lats.push_back(sign * (kPi / 2.0 - 2.0 * std::atan(k * spacing_m / two_r)));
    const double need = std::ceil(2.0 * kPi * rho_edge_m / spacing_m);
    if (need > kMaxColumns) {
      throw InputError(d.name, 0, "decimation", "a coarser moon_dem_decimation",
                       "the cap would need " + std::to_string(static_cast<long long>(need)) + " columns (at most " +
                           std::to_string(kMaxColumns) + ")");
    }
    columns = std::max(columns, static_cast<int>(need));
    (d.polar.south ? south_r : north_r) = d.radiusAt_m(sign * kPi / 2.0, 0.0);
  }
  base.insert(base.end(), cap_lats.begin(), cap_lats.end());
  std::sort(base.begin(), base.end(), std::greater<>());
  return ringMesh(base, columns, north_r, south_r,
                  [&](double lat, double lon) { return surface.radiusAt_m(lat, lon); }, frame,
                  name + " mesh " + std::to_string(base.size() + 1) + "x" + std::to_string(columns));
}

}  // namespace lnss::shapes
