#include "lnss/orbit/lunar_force_model.hpp"

#include <algorithm>
#include <cmath>

#include "lnss/core/constants.hpp"
#include "lnss/core/error.hpp"
#include "lnss/core/interpolation.hpp"
#include "lnss/core/text.hpp"
#include "lnss/core/units.hpp"
#include "lnss/orbit/kepler.hpp"
#include "lnss/frames/frames.hpp"

namespace lnss::orbit {

using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

const char* kSettingsFile = "force model settings";

GravityField loadField(const ForceModelSettings& s) {
  if (s.gravity_file.empty()) return defaultLunarGravity();
  const std::string ext = text::lower(s.gravity_file.extension().string());
  if (ext == ".grv") return readGrvFile(s.gravity_file, s.grv_gm_m3ps2, s.grv_radius_m);
  return readGravityFile(s.gravity_file);
}

// Fraction of the solar disc visible past one spherical occulting body (M&G §3.4.2). The radii
// (core/constants.hpp): the Sun's IAU 2015 nominal, the Earth's WGS 84 equatorial, the Moon's
// IAU mean.
// s_m: spacecraft relative to the occulting body; d_m: Sun relative to the spacecraft.
double visibleFraction(const Vector3d& s_m, const Vector3d& d_m, double body_radius_m) {
  const double sn = s_m.norm(), dn = d_m.norm();
  if (sn <= body_radius_m) return 0.0;
  const double a = std::asin(std::min(1.0, constants::kSunRadius_m / dn));  // apparent Sun radius
  const double b = std::asin(body_radius_m / sn);                 // apparent body radius
  const double c = std::acos(std::clamp(-s_m.dot(d_m) / (sn * dn), -1.0, 1.0));  // separation
  if (c >= a + b) return 1.0;                    // no overlap
  if (c <= b - a) return 0.0;                    // umbra
  if (c <= a - b) return 1.0 - (b * b) / (a * a);  // annular
  const double x = (c * c + a * a - b * b) / (2.0 * c);
  const double y = std::sqrt(std::max(0.0, a * a - x * x));
  const double area = a * a * std::acos(std::clamp(x / a, -1.0, 1.0)) +
                      b * b * std::acos(std::clamp((c - x) / b, -1.0, 1.0)) - c * y;
  return std::clamp(1.0 - area / (units::kPi * a * a), 0.0, 1.0);
}

}  // namespace

void ForceModelSettings::validate() const {
  std::vector<InputError> e;
  if (degree < 0) e.emplace_back(kSettingsFile, 0, "degree", "an integer >= 0", "got " + std::to_string(degree));
  if (order < 0 || order > degree)
    e.emplace_back(kSettingsFile, 0, "order", "0 <= order <= degree", "got " + std::to_string(order));
  if (!gravity_file.empty() && !std::filesystem::exists(gravity_file))
    e.emplace_back(kSettingsFile, 0, "gravity_file", "an existing .cof/.gfc/.grv file",
                   "'" + gravity_file.string() + "' does not exist");
  if (!gravity_file.empty() && gravity_file.extension() == ".grv" &&
      !(grv_gm_m3ps2 > 0 && grv_radius_m > 0))
    e.emplace_back(kSettingsFile, 0, "grv_gm_m3ps2", "GM and radius > 0 for a headerless .grv file");
  if (srp) {
    if (!(srp_area_m2 > 0)) e.emplace_back(kSettingsFile, 0, "srp_area_m2", "> 0 when srp is on");
    if (!(mass_kg > 0)) e.emplace_back(kSettingsFile, 0, "mass_kg", "> 0 when srp is on");
    if (!(cr >= 1.0 && cr <= 2.0)) e.emplace_back(kSettingsFile, 0, "cr", "1 <= cr <= 2", "got " + std::to_string(cr));
  }
  if (!(table_step_s >= 60.0 && table_step_s <= 6.0 * 3600.0))
    e.emplace_back(kSettingsFile, 0, "table_step_s", "60 s .. 6 h", "got " + std::to_string(table_step_s));
  if (!e.empty()) throw InputError::combine(e);
}

void LunarForceModel::RotationTable::eval(double t_s, double* out) const {
  if (!grid.covers(t_s)) {
    const auto at = [&](double s) { return (t0 + Duration::seconds(s)).toIso8601(TimeScale::TDB, 3) + " TDB"; };
    throw CoverageError("the force model's ICRF -> MoonPA attitude table", at(t_s), at(grid.first) + " .. " + at(grid.last()));
  }
  const interp::GridPoint g = grid.locate(t_s);
  const interp::CubicWeights w = interp::cubicHermite(g.s, grid.step).value;
  const double* y0 = &y[g.interval * 9];
  const double* y1 = y0 + 9;
  const double* d0 = &ydot[g.interval * 9];
  const double* d1 = d0 + 9;
  for (int i = 0; i < 9; ++i) out[i] = interp::apply(w, y0[i], d0[i], y1[i], d1[i]);
}

LunarForceModel::LunarForceModel(const ForceModelSettings& settings, const Ephemeris& ephemeris,
                                 const Epoch& t0, const Epoch& t1)
    : LunarForceModel(settings, loadField(settings), ephemeris, t0, t1) {}

LunarForceModel::LunarForceModel(const ForceModelSettings& settings, GravityField field,
                                 const Ephemeris& ephemeris, const Epoch& t0, const Epoch& t1)
    : settings_(settings),
      t0_(t0),
      gravity_((settings.validate(), field.truncated(settings.degree, settings.order))) {
  // The Earth and Sun tables (body_state_table.hpp: node velocities from differenced
  // positions, CoverageError outside the nodes) and the attitude table share one grid: nodes
  // every table_step_s over the span and one day either side (the integrator's stages and
  // the propagation's end steps stay inside).
  const double span_s = (t1 - t0).toSeconds();
  const double margin_s = units::kDay;
  const double h = settings_.table_step_s;
  earth_ = BodyStateTable(ephemeris, Body::Earth, Body::Moon, t0, 0.0, span_s, margin_s, h);
  sun_ = BodyStateTable(ephemeris, Body::Sun, Body::Moon, t0, 0.0, span_s, margin_s, h);
  rotation_.t0 = t0;
  rotation_.grid = earth_.grid();
  const std::size_t nodes = rotation_.grid.nodes;
  rotation_.y.resize(9 * nodes);
  rotation_.ydot.resize(9 * nodes);
  const Matrix3d P = moonMeToPa();
  for (std::size_t k = 0; k < nodes; ++k) {
    const Epoch t = t0 + Duration::seconds(rotation_.grid.first + static_cast<double>(k) * h);
    Matrix3d R, Rdot;  // ICRF -> MoonME
    icrfToMoonMe(t, R, Rdot);
    const Matrix3d Rpa = P * R, Rpadot = P * Rdot;
    for (int i = 0; i < 9; ++i) {  // column-major, as Eigen stores it
      rotation_.y[9 * k + i] = Rpa.data()[i];
      rotation_.ydot[9 * k + i] = Rpadot.data()[i];
    }
  }
  if (settings_.srp) {
    const double p_Npm2 = constants::kSolarIrradiance1Au_Wpm2 / units::kSpeedOfLight_mps;
    srp_k_ = p_Npm2 * units::kAstronomicalUnit * units::kAstronomicalUnit * settings_.cr *
             settings_.srp_area_m2 / settings_.mass_kg;
  }
}

Vector3d LunarForceModel::earthFromMoon_m(double dt_s) const { return earth_.position_m(dt_s); }

Vector3d LunarForceModel::sunFromMoon_m(double dt_s) const { return sun_.position_m(dt_s); }

Matrix3d LunarForceModel::rotationPaFromInertial(double dt_s) const {
  Matrix3d R;
  rotation_.eval(dt_s, R.data());
  return R;
}

double LunarForceModel::shadowFactor(double dt_s, const Vector3d& r_m) const {
  const Vector3d sun = sunFromMoon_m(dt_s);
  const Vector3d d = sun - r_m;
  const double moon = visibleFraction(r_m, d, constants::kMoonMeanRadius_m);
  if (moon == 0.0) return 0.0;
  return moon * visibleFraction(r_m - earthFromMoon_m(dt_s), d, constants::kWgs84A_m);
}

Vector3d LunarForceModel::acceleration(double dt_s, const Vector3d& r_m, const Vector3d&) const {
  const Matrix3d R_PI = rotationPaFromInertial(dt_s);
  Vector3d a = R_PI.transpose() * gravity_.acceleration(R_PI * r_m);
  if (settings_.earth) a += thirdBodyAcceleration(r_m, earthFromMoon_m(dt_s), constants::kEarthGm_m3ps2);
  if (settings_.sun || settings_.srp) {
    const Vector3d sun = sunFromMoon_m(dt_s);
    if (settings_.sun) a += thirdBodyAcceleration(r_m, sun, constants::kSunGm_m3ps2);
    if (settings_.srp) {
      const double nu = shadowFactor(dt_s, r_m);
      if (nu > 0.0) {
        const Vector3d d = r_m - sun;  // Sun -> spacecraft
        const double dn = d.norm();
        a += nu * srp_k_ / (dn * dn * dn) * d;
      }
    }
  }
  return a;
}

}  // namespace lnss::orbit
