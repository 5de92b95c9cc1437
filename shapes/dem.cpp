#include "lnss/shapes/dem.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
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
  auto number = [&](const char* key, bool required, double fallback) {
    const std::string* v = label.find(key, "IMAGE");
    if (v == nullptr) {
      if (required) throw InputError(file_name, 0, key, "a value in the IMAGE object", "missing");
      return fallback;
    }
    double x = 0.0;
    if (!parseNumber(*v, x)) throw InputError(file_name, 0, key, "a finite number", "got '" + *v + "'");
    return x;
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
  if (bits != 16.0) {
    throw InputError(file_name, 0, "SAMPLE_BITS", "16", "got " + std::to_string(bits));
  }
  const std::string* type = label.find("SAMPLE_TYPE", "IMAGE");
  if (type == nullptr) throw InputError(file_name, 0, "SAMPLE_TYPE", "LSB_INTEGER or MSB_INTEGER", "missing");
  const std::string t = unquote(*type);
  if (t == "LSB_INTEGER" || t == "PC_INTEGER") {
    d.little_endian = true;
  } else if (t == "MSB_INTEGER" || t == "INTEGER" || t == "SUN_INTEGER") {
    d.little_endian = false;
  } else {
    throw InputError(file_name, 0, "SAMPLE_TYPE", "LSB_INTEGER or MSB_INTEGER", "got '" + t + "'");
  }
  d.scale_m = number("SCALING_FACTOR", false, 1.0);
  d.offset_m = number("OFFSET", false, 0.0);
  if (d.scale_m == 0.0) throw InputError(file_name, 0, "SCALING_FACTOR", "a non-zero number");
  if (const std::string* img = label.find("^IMAGE")) {
    if (trim(*img).starts_with("(") || trim(*img).find_first_of("0123456789") == 0) {
      throw InputError(file_name, 0, "^IMAGE", "a plain image file name",
                       "got '" + *img + "' (attached labels and record offsets are not supported)");
    }
    d.image_file = unquote(*img);
  }
  return d;
}

double Dem::height_m(int line, int sample) const {
  return scale_m * dn[static_cast<std::size_t>(line) * samples + sample];
}
double Dem::radius_m(int line, int sample) const { return height_m(line, sample) + offset_m; }

double Dem::radiusAt_m(double lat_rad, double lon_rad) const {
  constexpr double kPi = std::numbers::pi;
  // Fractional pixel coordinates of the point, pixel centres at integers.
  const double y = (kPi / 2.0 - lat_rad) / kPi * lines - 0.5;
  double lon = std::fmod(lon_rad, 2.0 * kPi);
  if (lon < 0.0) lon += 2.0 * kPi;
  const double x = lon / (2.0 * kPi) * samples - 0.5;
  const double yc = std::clamp(y, 0.0, static_cast<double>(lines - 1));
  const int l0 = std::min(static_cast<int>(std::floor(yc)), lines - 1);
  const int l1 = std::min(l0 + 1, lines - 1);
  const double fy = yc - l0;
  const double xf = std::floor(x);
  const double fx = x - xf;
  const int s0 = ((static_cast<int>(xf) % samples) + samples) % samples;
  const int s1 = (s0 + 1) % samples;
  const double top = (1 - fx) * radius_m(l0, s0) + fx * radius_m(l0, s1);
  const double bot = (1 - fx) * radius_m(l1, s0) + fx * radius_m(l1, s1);
  return (1 - fy) * top + fy * bot;
}

double Dem::minHeight_m() const {
  return dn.empty() ? 0.0 : scale_m * *std::min_element(dn.begin(), dn.end());
}
double Dem::maxHeight_m() const {
  return dn.empty() ? 0.0 : scale_m * *std::max_element(dn.begin(), dn.end());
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
  const std::uint64_t expected = std::uint64_t(layout.lines) * std::uint64_t(layout.samples) * 2u;
  if (size != expected) {
    throw InputError(iname, 0, "LINES x LINE_SAMPLES x SAMPLE_BITS/8",
                     std::to_string(expected) + " bytes (" + std::to_string(layout.lines) + " x " +
                         std::to_string(layout.samples) + " x 2, from " + lname + ")",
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
  d.scale_m = layout.scale_m;
  d.offset_m = layout.offset_m;
  d.dn.resize(expected / 2);
  for (std::size_t i = 0; i < d.dn.size(); ++i) {
    const unsigned lo = layout.little_endian ? bytes[2 * i] : bytes[2 * i + 1];
    const unsigned hi = layout.little_endian ? bytes[2 * i + 1] : bytes[2 * i];
    d.dn[i] = static_cast<std::int16_t>(static_cast<std::uint16_t>(lo | (hi << 8)));
  }
  return d;
}

TriangleMesh demToMeshGrid(const Dem& dem, int rings, int columns, FrameId frame) {
  if (dem.lines < 2 || dem.samples < 3 || dem.dn.size() != std::size_t(dem.lines) * dem.samples) {
    throw InputError(dem.name, 0, "DEM", "a grid of at least 2 x 3 pixels");
  }
  if (rings < 2 || columns < 3 || rings > 100000 || columns > 200000) {
    throw InputError(dem.name, 0, "rings/columns", "rings >= 2 and columns >= 3",
                     "got " + std::to_string(rings) + " x " + std::to_string(columns));
  }
  constexpr double kPi = std::numbers::pi;
  TriangleMesh m;
  m.frame = frame;
  m.name = dem.name + " mesh " + std::to_string(rings) + "x" + std::to_string(columns);
  auto polar = [&](int line) {
    double s = 0.0;
    for (int k = 0; k < dem.samples; ++k) s += dem.radius_m(line, k);
    return s / dem.samples;
  };
  m.vertices_m.emplace_back(0.0, 0.0, polar(0));  // 0: north pole
  for (int i = 1; i < rings; ++i) {
    const double lat = kPi / 2.0 - kPi * i / rings;
    for (int j = 0; j < columns; ++j) {
      const double lon = 2.0 * kPi * j / columns;
      const double r = dem.radiusAt_m(lat, lon);
      m.vertices_m.emplace_back(r * std::cos(lat) * std::cos(lon), r * std::cos(lat) * std::sin(lon),
                                r * std::sin(lat));
    }
  }
  const auto south = static_cast<std::uint32_t>(m.vertices_m.size());
  m.vertices_m.emplace_back(0.0, 0.0, -polar(dem.lines - 1));
  auto at = [&](int ring, int col) {  // ring 1..rings-1
    return static_cast<std::uint32_t>(1 + (ring - 1) * columns + (col % columns));
  };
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

TriangleMesh demToMesh(const Dem& dem, int decimation, FrameId frame) {
  if (decimation < 1) {
    throw InputError(dem.name, 0, "decimation", "an integer >= 1", "got " + std::to_string(decimation));
  }
  return demToMeshGrid(dem, std::max(2, dem.lines / decimation), std::max(3, dem.samples / decimation),
                       frame);
}

}  // namespace lnss::shapes
