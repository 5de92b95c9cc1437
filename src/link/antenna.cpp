#include "lnss/link/antenna.hpp"

#include "lnss/core/read_file.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <complex>
#include <fstream>
#include <sstream>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "lnss/core/error.hpp"
#include "lnss/core/text.hpp"
#include "lnss/core/units.hpp"

namespace lnss::link {
namespace {

constexpr double kTableStep_deg = 0.01;

// Power pattern of the two-ring model (antenna.hpp), relative units.
double ringPower(const RingArrayParameters& p, double t) {
  const double s = std::sin(t);
  const std::complex<double> af =
      std::cyl_bessel_j(0.0, units::kTwoPi * p.inner_ring_radius_wavelengths * s) +
      p.outer_ring_amplitude * std::polar(1.0, p.outer_ring_phase_rad) *
          std::cyl_bessel_j(0.0, units::kTwoPi * p.outer_ring_radius_wavelengths * s);
  const double element = (t < units::kPi / 2 ? std::pow(std::cos(t), p.element_exponent) : 0.0) +
                         std::pow(10.0, p.back_floor_db / 10.0);
  return std::norm(af) * element;
}

// Linear interpolation in a sorted abscissa (clamped at the ends).
double interp(const std::vector<double>& x, const std::vector<double>& y, double v) {
  if (v <= x.front()) return y.front();
  if (v >= x.back()) return y.back();
  const auto it = std::upper_bound(x.begin(), x.end(), v);
  const std::size_t i = static_cast<std::size_t>(it - x.begin()) - 1;
  const double f = (v - x[i]) / (x[i + 1] - x[i]);
  return y[i] + f * (y[i + 1] - y[i]);
}

double wrapTwoPi(double a) {
  a = std::fmod(a, units::kTwoPi);
  return a < 0 ? a + units::kTwoPi : a;
}

}  // namespace

void RingArrayParameters::validate(const std::string& where) const {
  std::vector<InputError> errors;
  auto need = [&](bool ok, const char* field, const char* expected) {
    if (!ok) errors.emplace_back(where, 0, field, expected, "");
  };
  need(std::isfinite(inner_ring_radius_wavelengths) && inner_ring_radius_wavelengths > 0, "inner_ring_radius_wavelengths", "a positive radius");
  need(std::isfinite(outer_ring_radius_wavelengths) && outer_ring_radius_wavelengths > 0, "outer_ring_radius_wavelengths", "a positive radius");
  need(std::isfinite(outer_ring_amplitude) && outer_ring_amplitude >= 0, "outer_ring_amplitude", "an amplitude >= 0");
  need(std::isfinite(outer_ring_phase_rad), "outer_ring_phase_rad", "a finite phase");
  need(std::isfinite(element_exponent) && element_exponent >= 0 && element_exponent <= 100, "element_exponent", "an exponent in [0, 100]");
  need(std::isfinite(back_floor_db) && back_floor_db <= 0 && back_floor_db >= -100, "back_floor_db", "a floor in [-100, 0] dB");
  need(std::isfinite(gain_correction_db) && std::abs(gain_correction_db) <= 20, "gain_correction_db", "a correction within +-20 dB");
  if (!errors.empty()) throw InputError::combine(errors);
}

RingArrayPattern::RingArrayPattern(const RingArrayParameters& p, std::string label)
    : p_(p), label_(std::move(label)) {
  p_.validate(label_);
  // Directivity normalisation: (1/4 pi) integral P dOmega = (1/2) integral_0^pi P sin t dt
  // (Simpson, 0.01 deg: the pattern has ~10 lobes over pi, far below the step).
  const int n = static_cast<int>(std::lround(180.0 / kTableStep_deg));
  std::vector<double> power(n + 1);
  // 18 001 angles with two Bessel functions each (~1 us apiece): in parallel, every process that
  // builds its link budget pays it for each block model at start-up.
  tbb::parallel_for(tbb::blocked_range<int>(0, n + 1, 1024), [&](const tbb::blocked_range<int>& r) {
    for (int i = r.begin(); i != r.end(); ++i) power[i] = ringPower(p_, i * kTableStep_deg * units::kDegree);
  });
  double sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    sum += w * power[i] * std::sin(i * kTableStep_deg * units::kDegree);
  }
  const double mean_power = 0.5 * sum * (kTableStep_deg * units::kDegree) / 3.0;
  if (!(mean_power > 0)) throw InputError(label_, 0, "", "a pattern with radiated power", "the model radiates nothing");
  table_dbi_.resize(n + 1);
  for (int i = 0; i <= n; ++i)
    table_dbi_[i] = 10.0 * std::log10(std::max(power[i], 1e-30) / mean_power) - p_.gain_correction_db;
}

double RingArrayPattern::gain_dbi(double t, double) const {
  const double x = std::clamp(t / units::kDegree, 0.0, 180.0) / kTableStep_deg;
  const std::size_t i = std::min(static_cast<std::size_t>(x), table_dbi_.size() - 2);
  const double f = x - static_cast<double>(i);
  return table_dbi_[i] + f * (table_dbi_[i + 1] - table_dbi_[i]);
}

TablePattern::TablePattern(std::vector<double> t, std::vector<double> g, std::string label)
    : t_rad_(std::move(t)), g_dbi_(std::move(g)), label_(std::move(label)) {
  if (t_rad_.size() < 2 || t_rad_.size() != g_dbi_.size())
    throw InputError(label_, 0, "theta", "at least two (angle, gain) samples", "");
}

double TablePattern::gain_dbi(double t, double) const { return interp(t_rad_, g_dbi_, t); }

GridPattern::GridPattern(std::vector<double> t, std::vector<double> phi, std::vector<double> g, std::string label)
    : t_rad_(std::move(t)), phi_rad_(std::move(phi)), g_dbi_(std::move(g)), label_(std::move(label)) {
  if (t_rad_.size() < 2 || phi_rad_.size() < 2 || g_dbi_.size() != t_rad_.size() * phi_rad_.size())
    throw InputError(label_, 0, "", "a grid of at least 2 x 2 samples", "");
}

double GridPattern::gain_dbi(double t, double azimuth) const {
  // Row bracket in t (clamped), column bracket in phi (periodic, uniform spacing).
  const std::size_t nt = t_rad_.size(), np = phi_rad_.size();
  double ft = 0.0;
  std::size_t i = 0;
  if (t >= t_rad_.back()) {
    i = nt - 2;
    ft = 1.0;
  } else if (t > t_rad_.front()) {
    i = static_cast<std::size_t>(std::upper_bound(t_rad_.begin(), t_rad_.end(), t) - t_rad_.begin()) - 1;
    ft = (t - t_rad_[i]) / (t_rad_[i + 1] - t_rad_[i]);
  }
  const double step = units::kTwoPi / static_cast<double>(np);
  const double x = wrapTwoPi(azimuth - phi_rad_.front()) / step;
  const std::size_t j = static_cast<std::size_t>(x) % np, j1 = (j + 1) % np;
  const double fp = x - std::floor(x);
  auto at = [&](std::size_t r, std::size_t c) { return g_dbi_[r * np + c]; };
  const double g0 = at(i, j) + fp * (at(i, j1) - at(i, j));
  const double g1 = at(i + 1, j) + fp * (at(i + 1, j1) - at(i + 1, j));
  return g0 + ft * (g1 - g0);
}

ParabolicBeamPattern::ParabolicBeamPattern(double g0, double bw, double floor, const std::string& where)
    : g0_dbi_(g0), bw_rad_(bw), floor_dbi_(floor) {
  std::vector<InputError> errors;
  if (!std::isfinite(g0) || g0 < -20 || g0 > 80)
    errors.emplace_back(where, 0, "boresight_gain_dbi", "a gain in [-20, 80] dBi", "");
  if (!std::isfinite(bw) || bw <= 0 || bw > units::kPi)
    errors.emplace_back(where, 0, "beamwidth_3db_deg", "a beamwidth in (0, 180] deg", "got " + std::to_string(bw / units::kDegree));
  if (!std::isfinite(floor) || floor > g0)
    errors.emplace_back(where, 0, "sidelobe_floor_dbi", "a floor at or below the boresight gain", "");
  if (!errors.empty()) throw InputError::combine(errors);
}

double ParabolicBeamPattern::gain_dbi(double t, double) const {
  const double x = t / bw_rad_;
  return std::max(g0_dbi_ - 12.0 * x * x, floor_dbi_);
}

std::string ParabolicBeamPattern::describe() const {
  std::ostringstream o;
  o << "parabolic main lobe " << g0_dbi_ << " dBi, 3 dB beamwidth " << bw_rad_ / units::kDegree
    << " deg, floor " << floor_dbi_ << " dBi";
  return o.str();
}

namespace {

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream s(line);
  while (std::getline(s, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

double number(const std::string& cell, const std::string& file, int line, const std::string& column) {
  const std::string c(text::trim(cell));
  double v = 0.0;
  const auto [p, ec] = std::from_chars(c.data(), c.data() + c.size(), v);
  if (c.empty()) throw InputError(file, line, column, "a number", "the cell is empty (a gap in the pattern)");
  if (ec != std::errc() || p != c.data() + c.size() || !std::isfinite(v))
    throw InputError(file, line, column, "a finite number", "got '" + c + "'");
  return v;
}

// Checks a sorted angle axis for gaps: rows must reach 90 deg from 0 in steps <= 5 deg.
void checkThetaAxis(const std::vector<double>& t_deg, const std::vector<int>& lines, const std::string& name) {
  for (std::size_t i = 1; i < t_deg.size(); ++i) {
    if (!(t_deg[i] > t_deg[i - 1]))
      throw InputError(name, lines[i], "theta", "strictly increasing off-boresight angles", "");
    if (t_deg[i] - t_deg[i - 1] > 5.0 + 1e-9)
      throw InputError(name, lines[i], "theta", "angle steps of at most 5 deg (no gaps)",
                       "a step of " + std::to_string(t_deg[i] - t_deg[i - 1]) + " deg");
  }
  if (t_deg.empty() || t_deg.front() > 1e-9 || t_deg.back() < 90.0 - 1e-9)
    throw InputError(name, lines.empty() ? 0 : lines.back(), "theta", "rows covering 0 to 90 deg off boresight",
                     t_deg.empty() ? "no rows" : "they span " + std::to_string(t_deg.front()) + ".." + std::to_string(t_deg.back()) + " deg");
}

}  // namespace

std::unique_ptr<AntennaPattern> parsePattern(const std::string& text, const std::string& name, double offset_db) {
  std::istringstream in(text);
  std::string line;
  int lineno = 0;
  std::vector<std::string> header;
  int header_line = 0;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> row_lines;
  while (std::getline(in, line)) {
    ++lineno;
    const std::string t(text::trim(line));
    if (t.empty() || t[0] == '#' || t[0] == '%') continue;
    if (header.empty()) {
      header = splitCsv(t);
      header_line = lineno;
      continue;
    }
    rows.push_back(splitCsv(t));
    row_lines.push_back(lineno);
  }
  if (header.empty()) throw InputError(name, 0, "header", "a header line (theta_deg,gain_dbi or theta_deg,phi_0,...)", "the file is empty");
  const std::string h0(text::trim(header[0]));
  if (h0 != "theta_deg" && h0 != "theta (deg)")
    throw InputError(name, header_line, "header", "first column theta_deg", "got '" + h0 + "'");
  if (rows.empty()) throw InputError(name, header_line, "rows", "pattern rows after the header", "none");
  for (std::size_t r = 0; r < rows.size(); ++r)
    if (rows[r].size() != header.size())
      throw InputError(name, row_lines[r], "row", std::to_string(header.size()) + " cells like the header",
                       std::to_string(rows[r].size()) + " cells (a gap in the pattern)");

  if (header.size() == 2) {  // 1-D table
    std::vector<double> t_deg, g;
    for (std::size_t r = 0; r < rows.size(); ++r) {
      t_deg.push_back(number(rows[r][0], name, row_lines[r], "theta_deg"));
      g.push_back(number(rows[r][1], name, row_lines[r], std::string(text::trim(header[1]))) + offset_db);
    }
    checkThetaAxis(t_deg, row_lines, name);
    std::vector<double> t_rad(t_deg.size());
    std::transform(t_deg.begin(), t_deg.end(), t_rad.begin(), [](double d) { return d * units::kDegree; });
    return std::make_unique<TablePattern>(std::move(t_rad), std::move(g), "table " + name);
  }

  // 2-D grid: phi columns phi_<deg>, uniform over 360 deg.
  std::vector<double> phi_deg;
  for (std::size_t c = 1; c < header.size(); ++c) {
    const std::string hc(text::trim(header[c]));
    if (hc.rfind("phi_", 0) != 0) throw InputError(name, header_line, "header", "columns phi_<deg> after theta_deg", "got '" + hc + "'");
    phi_deg.push_back(number(hc.substr(4), name, header_line, hc));
  }
  const double step = 360.0 / static_cast<double>(phi_deg.size());
  for (std::size_t c = 0; c < phi_deg.size(); ++c)
    if (std::abs(phi_deg[c] - (phi_deg[0] + step * static_cast<double>(c))) > 1e-6)
      throw InputError(name, header_line, "phi_" + std::string(text::trim(header[c + 1]).substr(4)), "azimuth columns uniformly spaced over 360 deg", "");
  // Rows with theta >= 0 define the grid; theta < 0 rows fold onto (|theta|, phi + 180).
  std::vector<double> t_deg;
  std::vector<int> t_lines;
  std::vector<std::vector<double>> pos;
  std::vector<std::pair<double, std::vector<double>>> neg;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const double t = number(rows[r][0], name, row_lines[r], "theta_deg");
    std::vector<double> v;
    for (std::size_t c = 1; c < header.size(); ++c) v.push_back(number(rows[r][c], name, row_lines[r], std::string(text::trim(header[c]))) + offset_db);
    if (t >= 0) {
      t_deg.push_back(t);
      t_lines.push_back(row_lines[r]);
      pos.push_back(std::move(v));
    } else {
      neg.emplace_back(-t, std::move(v));
    }
  }
  if (t_deg.empty()) {  // only the negative half given: fold it completely
    std::sort(neg.begin(), neg.end(), [](auto& a, auto& b) { return a.first < b.first; });
    const std::size_t half = phi_deg.size() / 2;
    for (auto& [t, v] : neg) {
      std::vector<double> f(v.size());
      for (std::size_t c = 0; c < v.size(); ++c) f[c] = v[(c + half) % v.size()];
      t_deg.push_back(t);
      t_lines.push_back(0);
      pos.push_back(std::move(f));
    }
  }
  checkThetaAxis(t_deg, t_lines, name);
  std::vector<double> t_rad, phi_rad, g;
  for (double d : t_deg) t_rad.push_back(d * units::kDegree);
  for (double d : phi_deg) phi_rad.push_back(d * units::kDegree);
  for (auto& row : pos) g.insert(g.end(), row.begin(), row.end());
  return std::make_unique<GridPattern>(std::move(t_rad), std::move(phi_rad), std::move(g), "grid " + name);
}

std::unique_ptr<AntennaPattern> readPatternFile(const std::filesystem::path& path, double offset_db) {
  return parsePattern(readFileText(path, "a readable antenna pattern file"), path.string(), offset_db);
}

BeamEdges beamEdges(const AntennaPattern& p) {
  std::vector<double> g(901);
  for (std::size_t i = 0; i < g.size(); ++i) g[i] = p.gain_dbi(0.1 * static_cast<double>(i) * units::kDegree, 0.0);
  const double peak = *std::max_element(g.begin(), g.end());
  std::vector<double> nulls;
  for (std::size_t i = 1; i + 1 < g.size() && nulls.size() < 2; ++i)
    if (g[i] < g[i - 1] && g[i] <= g[i + 1] && g[i] < peak - 10.0) nulls.push_back(0.1 * static_cast<double>(i));
  return {nulls.size() > 0 ? nulls[0] : 0.0, nulls.size() > 1 ? nulls[1] : 0.0};
}

}  // namespace lnss::link
