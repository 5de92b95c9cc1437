#include "lnss/timing/clock.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>
#include <toml++/toml.h>

#include "lnss/core/error.hpp"
#include "lnss/core/read_file.hpp"
#include "lnss/core/text.hpp"

namespace lnss::timing {
namespace {

std::string knownNames(const std::vector<ClockModel>& clocks) {
  std::string s;
  for (const ClockModel& c : clocks) s += (s.empty() ? "" : ", ") + c.name;
  return s;
}

// Rows of (1): sigma_y^2 = [1/(2 tau), 2 ln2, 2 pi^2 tau / 3] . (h0, h_-1, h_-2).
Eigen::RowVector3d allanBasis(double tau_s) {
  return {1.0 / (2.0 * tau_s), 2.0 * std::numbers::ln2,
          2.0 * std::numbers::pi * std::numbers::pi / 3.0 * tau_s};
}

}  // namespace

void ClockModel::validate(const std::string& file) const {
  std::vector<InputError> problems;
  auto check = [&](const char* field, double v) {
    if (!std::isfinite(v) || v < 0.0)
      problems.emplace_back(file, 0, name + "." + field, "a finite number >= 0", "got " + std::to_string(v));
  };
  if (name.empty()) problems.emplace_back(file, 0, "name", "a clock name");
  check("h0", h0);
  check("h_m1", h_m1);
  check("h_m2", h_m2);
  check("tdev_per_day_s", tdev_per_day_s);
  if (problems.empty() && h0 == 0.0 && h_m1 == 0.0 && h_m2 == 0.0)
    problems.emplace_back(file, 0, name + ".h0", "at least one h coefficient > 0",
                          "a noiseless clock makes the filter's Q singular");
  if (!problems.empty()) throw InputError::combine(problems);
}

const std::vector<ClockModel>& builtinClocks() {
  // Table 2 of the paper (h0 [s], h-1 [1], h-2 [1/s], TDEV per day [s]).
  static const std::vector<ClockModel> clocks{
      {"CSAC", 1.3e-20, 1.0e-24, 3.7e-29, 1.5e-6},
      {"MAC", 4.7e-22, 1.2e-25, 1.7e-30, 1.7e-7},
      {"PRS-10", 1.3e-22, 2.3e-26, 3.3e-31, 7.0e-8},
      {"RAFS", 8.0e-24, 0.0, 0.0, 4.8e-9},
      {"DSAC", 1.8e-27, 0.0, 0.0, 4.0e-11},
  };
  return clocks;
}

ClockModel findClock(const std::vector<ClockModel>& clocks, std::string_view name) {
  for (const ClockModel& c : clocks)
    if (text::iequals(c.name, name)) return c;
  throw UsageError("unknown clock '" + std::string(name) + "'; known clocks: " + knownNames(clocks));
}

ClockModel builtinClock(std::string_view name) { return findClock(builtinClocks(), name); }

double allanVariance(const ClockModel& c, double tau_s) {
  return allanBasis(tau_s).dot(Eigen::Vector3d(c.h0, c.h_m1, c.h_m2));
}

ClockModel clockFromAllanDeviation(std::string name, const std::vector<AdevPoint>& points,
                                   double tdev_per_day_s, const std::string& file,
                                   const std::string& field) {
  std::vector<InputError> problems;
  if (points.size() < 3)
    problems.emplace_back(file, 0, field, "at least 3 (tau_s, adev) points to fit h0, h_-1, h_-2",
                          "got " + std::to_string(points.size()));
  std::set<double> taus;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const AdevPoint& p = points[i];
    const std::string f = field + "[" + std::to_string(i) + "]";
    if (!std::isfinite(p.tau_s) || p.tau_s <= 0.0)
      problems.emplace_back(file, 0, f, "tau_s > 0 and finite", "got " + std::to_string(p.tau_s));
    if (!std::isfinite(p.adev) || p.adev <= 0.0)
      problems.emplace_back(file, 0, f, "adev > 0 and finite", "got " + std::to_string(p.adev));
    if (!taus.insert(p.tau_s).second)
      problems.emplace_back(file, 0, f, "distinct tau_s", "tau_s " + std::to_string(p.tau_s) + " repeats");
  }
  if (!problems.empty()) throw InputError::combine(problems);

  const auto n = static_cast<Eigen::Index>(points.size());
  Eigen::MatrixXd A(n, 3);
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double avar = points[static_cast<std::size_t>(i)].adev * points[static_cast<std::size_t>(i)].adev;
    A.row(i) = allanBasis(points[static_cast<std::size_t>(i)].tau_s) / avar;  // relative residuals
    b(i) = 1.0;
  }
  // Column scaling: the three basis functions differ by many orders of magnitude.
  const Eigen::Vector3d scale = A.colwise().norm().transpose();
  const Eigen::MatrixXd As = A * scale.cwiseInverse().asDiagonal();
  double best_cost = std::numeric_limits<double>::infinity();
  Eigen::Vector3d best = Eigen::Vector3d::Zero();
  for (int mask = 1; mask < 8; ++mask) {  // every non-empty subset of free coefficients
    std::vector<Eigen::Index> cols;
    for (int j = 0; j < 3; ++j)
      if (mask & (1 << j)) cols.push_back(j);
    Eigen::MatrixXd sub(n, static_cast<Eigen::Index>(cols.size()));
    for (std::size_t k = 0; k < cols.size(); ++k) sub.col(static_cast<Eigen::Index>(k)) = As.col(cols[k]);
    const Eigen::VectorXd xs = sub.colPivHouseholderQr().solve(b);
    if ((xs.array() < 0.0).any() || !xs.allFinite()) continue;
    const double cost = (sub * xs - b).squaredNorm();
    if (cost < best_cost) {
      best_cost = cost;
      best.setZero();
      for (std::size_t k = 0; k < cols.size(); ++k) best(cols[k]) = xs(static_cast<Eigen::Index>(k)) / scale(cols[k]);
    }
  }
  if (!std::isfinite(best_cost))
    throw InputError(file, 0, field, "Allan deviation points that a power-law model can fit");
  ClockModel c{std::move(name), best(0), best(1), best(2), tdev_per_day_s};
  c.validate(file);
  return c;
}

std::vector<ClockModel> parseClockTable(std::string_view toml_text, const std::string& file) {
  toml::table root;
  try {
    root = toml::parse(toml_text, file);
  } catch (const toml::parse_error& e) {
    throw InputError(file, e.source().begin.line, "", "valid TOML", std::string(e.description()));
  }
  std::vector<InputError> problems;
  std::vector<ClockModel> out;
  for (auto&& [key, node] : root) {
    if (key.str() != "clocks")
      problems.emplace_back(file, node.source().begin.line, std::string(key.str()), "only [[clocks]] tables");
  }
  const toml::array* arr = root["clocks"].as_array();
  if (!arr || arr->empty()) {
    problems.emplace_back(file, 0, "clocks", "at least one [[clocks]] table");
    throw InputError::combine(problems);
  }
  std::set<std::string> names;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const std::string where = "clocks[" + std::to_string(i) + "]";
    const toml::table* t = (*arr)[i].as_table();
    if (!t) {
      problems.emplace_back(file, (*arr)[i].source().begin.line, where, "a table");
      continue;
    }
    const std::size_t line = t->source().begin.line;
    auto number = [&](const char* k, bool required, double fallback) -> double {
      const toml::node* n = t->get(k);
      if (!n) {
        if (required) problems.emplace_back(file, line, where + "." + k, "a number");
        return fallback;
      }
      if (auto v = n->value<double>()) return *v;
      problems.emplace_back(file, n->source().begin.line, where + "." + k, "a number");
      return fallback;
    };
    for (auto&& [k, n] : *t) {
      static const std::set<std::string, std::less<>> allowed{"name", "h0", "h_m1", "h_m2", "tdev_per_day_s", "adev"};
      if (!allowed.count(k.str()))
        problems.emplace_back(file, n.source().begin.line, where + "." + std::string(k.str()),
                              "one of name, h0, h_m1, h_m2, tdev_per_day_s, adev");
    }
    ClockModel c;
    if (auto nm = t->get_as<std::string>("name")) c.name = nm->get();
    else problems.emplace_back(file, line, where + ".name", "a clock name (string)");
    if (!c.name.empty() && !names.insert(c.name).second)
      problems.emplace_back(file, line, where + ".name", "unique clock names", "'" + c.name + "' repeats");
    c.tdev_per_day_s = number("tdev_per_day_s", false, 0.0);
    const bool has_h = t->contains("h0") || t->contains("h_m1") || t->contains("h_m2");
    if (const toml::node* a = t->get("adev")) {
      if (has_h) {
        problems.emplace_back(file, a->source().begin.line, where + ".adev", "either h0/h_m1/h_m2 or adev, not both");
        continue;
      }
      std::vector<AdevPoint> pts;
      const toml::array* pa = a->as_array();
      bool ok = pa != nullptr;
      if (pa) {
        for (const toml::node& pn : *pa) {
          const toml::array* pair = pn.as_array();
          if (!pair || pair->size() != 2 || !(*pair)[0].value<double>() || !(*pair)[1].value<double>()) {
            ok = false;
            break;
          }
          pts.push_back({*(*pair)[0].value<double>(), *(*pair)[1].value<double>()});
        }
      }
      if (!ok) {
        problems.emplace_back(file, a->source().begin.line, where + ".adev", "an array of [tau_s, adev] number pairs");
        continue;
      }
      try {
        out.push_back(clockFromAllanDeviation(c.name, pts, c.tdev_per_day_s, file, where + ".adev"));
      } catch (const InputError& e) {
        problems.push_back(e);
      }
      continue;
    }
    c.h0 = number("h0", true, 0.0);
    c.h_m1 = number("h_m1", true, 0.0);
    c.h_m2 = number("h_m2", true, 0.0);
    try {
      c.validate(file);
    } catch (const InputError& e) {
      problems.push_back(e);
    }
    out.push_back(c);
  }
  if (!problems.empty()) throw InputError::combine(problems);
  return out;
}

std::vector<ClockModel> readClockTable(const std::string& path) {
  return parseClockTable(readFileText(path, "a readable clock table (TOML)"), path);
}

}  // namespace lnss::timing
