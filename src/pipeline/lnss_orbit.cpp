#include "lnss/pipeline/lnss_orbit.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <variant>

#include "lnss/core/constants.hpp"
#include "lnss/core/error.hpp"
#include "lnss/core/units.hpp"
#include "lnss/orbit/cr3bp.hpp"
#include "lnss/orbit/kepler.hpp"
#include "lnss/orbit/nrho.hpp"
#include "lnss/orbit/oem.hpp"

namespace lnss::pipeline {
namespace {

// The epochs of a sampled span: every step from start, and stop itself.
std::vector<Epoch> spanEpochs(const Epoch& start, const Epoch& stop, const Duration& step) {
  if (!(stop > start)) throw Error("LnssOrbit::propagate: stop must follow start");
  const TimeGrid grid = TimeGrid::inclusive(start, stop, step);
  std::vector<Epoch> epochs;
  epochs.reserve(static_cast<std::size_t>(grid.count) + 1);
  for (std::int64_t i = 0; i < grid.count; ++i) epochs.push_back(grid.at(i));
  if (epochs.back() != stop) epochs.push_back(stop);
  return epochs;
}

// Two-body period of a state about the Moon; a day where it is not bound.
Duration twoBodyPeriod(const PosVel& x) {
  const double energy = 0.5 * x.velocity_mps.squaredNorm() - constants::kMoonGm_m3ps2 / x.position_m.norm();
  if (!(energy < 0)) return Duration::days(1.0);
  const double a = -constants::kMoonGm_m3ps2 / (2.0 * energy);
  return Duration::seconds(2.0 * std::numbers::pi * std::sqrt(a * a * a / constants::kMoonGm_m3ps2));
}

}  // namespace

orbit::PropagatorSettings propagatorSettings(const scene::PropagationChoice& p) {
  orbit::PropagatorSettings ps;
  using I = scene::PropagationChoice::Integrator;
  ps.integrator = p.integrator == I::Rkf78 ? orbit::Integrator::Rkf78
                  : p.integrator == I::Abm ? orbit::Integrator::Abm
                                           : orbit::Integrator::Auto;
  ps.abs_tol_m = p.abs_tol_m;
  ps.rel_tol = p.rel_tol;
  ps.abm_step_s = p.abm_step_s;
  return ps;
}

namespace {

// Keplerian and Cartesian orbits: an initial MoonInertial state, flown by the scene's
// [propagation] (numerical: lunar field + Earth/Sun third bodies; or two-body).
class PropagatedOrbit final : public LnssOrbit {
 public:
  PropagatedOrbit(std::string name, const PosVel& x0, const Epoch& epoch, const OrbitDynamics& dyn)
      : LnssOrbit(std::move(name)), x0_(x0), epoch_(epoch), dyn_(dyn) {}

  std::string model() const override {
    if (dyn_.two_body) return "two-body (Moon point mass, GM 4902.800066 km^3/s^2)";
    const orbit::ForceModelSettings& f = dyn_.force;
    std::string m = orbit::integratorDescription(dyn_.propagator, x0_) + " with lunar gravity " +
                    (f.gravity_file.empty() ? std::string("GL0660B (built-in)") : dyn_.gravity.name) + " " +
                    std::to_string(f.degree) + "x" + std::to_string(f.order);
    if (f.earth) m += " + Earth";
    if (f.sun) m += " + Sun";
    if (f.srp) m += " + SRP";
    return m;
  }

  orbit::Trajectory propagate(const Epoch& start, const Epoch& stop, const Duration& step) const override {
    if (dyn_.two_body) {
      std::vector<orbit::Trajectory::Node> nodes;
      for (const Epoch& t : spanEpochs(start, stop, step))
        nodes.push_back({t, orbit::propagateTwoBody(x0_, constants::kMoonGm_m3ps2, (t - epoch_).toSeconds()), {}});
      return orbit::Trajectory(FrameId::MoonInertial, std::move(nodes), {}, name());
    }
    if (!(stop > start)) throw Error("LnssOrbit::propagate: stop must follow start");
    // The integrator lands a step on every output node, so a fine output grid would force
    // fine steps: integrate to nodes at most kNodeStep apart, keep the force model's
    // acceleration at each node, and interpolate with quintic Hermite (measured error at
    // 300 s nodes: 1.3-1.4 cm for the ELFO and the LLO, tests/orbit/oem).
    const Duration kNodeStep = Duration::seconds(300.0);
    const Duration node_step = step < kNodeStep ? kNodeStep : step;
    const PosVel x_start = moveTo(x0_, epoch_, start);
    const orbit::LunarForceModel force(dyn_.force, dyn_.gravity, dyn_.ephemeris, start, stop);
    const orbit::NumericalPropagator prop(force, dyn_.propagator);
    const orbit::PropagationResult r = prop.propagate(x_start, stop - start, node_step);
    std::vector<orbit::Trajectory::Node> nodes;
    for (const StateVector& sv : r.samples) {
      nodes.push_back({sv.epoch, sv.pv,
                       force.acceleration((sv.epoch - start).toSeconds(), sv.pv.position_m, sv.pv.velocity_mps)});
    }
    orbit::Trajectory dense(FrameId::MoonInertial, std::move(nodes), {}, name());
    return node_step == step ? dense : dense.resampled(step);
  }

  PosVel propagateTo(const Epoch& t) const override { return moveTo(x0_, epoch_, t); }
  Duration nominalPeriod() const override { return twoBodyPeriod(x0_); }

 private:
  // x at `from` flown to `to` with the scene's model.
  PosVel moveTo(const PosVel& x, const Epoch& from, const Epoch& to) const {
    if (from == to) return x;
    if (dyn_.two_body) return orbit::propagateTwoBody(x, constants::kMoonGm_m3ps2, (to - from).toSeconds());
    const Epoch lo = std::min(from, to), hi = std::max(from, to);
    const orbit::LunarForceModel force(dyn_.force, dyn_.gravity, dyn_.ephemeris, lo, hi);
    const orbit::NumericalPropagator prop(force, dyn_.propagator);
    return prop.propagateTo(x, (from - lo).toSeconds(), (to - lo).toSeconds());
  }
  PosVel x0_;
  Epoch epoch_;
  const OrbitDynamics& dyn_;
};

// The L2 southern NRHO, designed over the requested span and flown in its own model.
class DesignedNrho final : public LnssOrbit {
 public:
  DesignedNrho(std::string name, const scene::NrhoOrbit& s, const OrbitDynamics& dyn)
      : LnssOrbit(std::move(name)), s_(s), dyn_(dyn),
        phase_(dyn.frames.convert(StateVector{s.phase.epoch, s.phase.frame, {s.phase.position_m, s.phase.velocity_mps}},
                                  FrameId::MoonInertial)) {
    const orbit::Cr3bpSystem sys = orbit::Cr3bpSystem::earthMoon();
    period_ = Duration::seconds(
        orbit::continueL2HaloToPerilune(sys, orbit::HaloFamily::L2Southern, s.perilune_radius_m).period_nd * sys.time_s);
  }

  std::string model() const override {
    std::string m = "L2 southern NRHO, perilune " + std::to_string(s_.perilune_radius_m / 1e3) +
                    " km: CR3BP continuation + ephemeris-model multiple shooting (Moon, Earth, Sun point masses)";
    if (s_.hold_period_band) {  // the band NrhoSettings holds (its defaults)
      const orbit::NrhoSettings d;
      char b[96];
      std::snprintf(b, sizeof b, "; every period held in %.1f-%.1f d (phase not anchored)",
                    d.min_period.toSeconds() / units::kDay, d.max_period.toSeconds() / units::kDay);
      m += b;
    }
    return m;
  }

  orbit::Trajectory propagate(const Epoch& start, const Epoch& stop, const Duration& step) const override {
    const std::vector<Epoch> epochs = spanEpochs(start, stop, step);
    const orbit::NrhoSettings ns = settings(start, stop);
    const orbit::NrhoSolution sol = orbit::designNrho(ns, dyn_.ephemeris);
    const auto model = orbit::makeNrhoForceModel(ns, dyn_.ephemeris);
    std::vector<orbit::Trajectory::Node> nodes;
    for (const StateVector& sv : orbit::sampleNrho(sol, *model, epochs)) nodes.push_back({sv.epoch, sv.pv, {}});
    return orbit::Trajectory(FrameId::MoonInertial, std::move(nodes), {}, name());
  }

  PosVel propagateTo(const Epoch& t) const override {
    // Design over a short arc around t (the corrector needs a few revolutions).
    return propagate(t - Duration::days(1.0), t + Duration::days(14.0), Duration::hours(1.0)).state(t);
  }
  Duration nominalPeriod() const override { return period_; }

 private:
  orbit::NrhoSettings settings(const Epoch& start, const Epoch& stop) const {
    orbit::NrhoSettings ns;
    ns.start = start;
    ns.span = stop - start;
    ns.perilune_radius_m = s_.perilune_radius_m;
    ns.phase_reference = phase_;
    if (s_.hold_period_band) {  // the bands instead of the anchor (NrhoSettings::hold_bands)
      ns.hold_bands = true;
      ns.anchor_weight = 0.0;
    }
    return ns;
  }
  scene::NrhoOrbit s_;
  const OrbitDynamics& dyn_;
  StateVector phase_;  //!< MoonInertial
  Duration period_;
};

// A trajectory read from a CCSDS OEM file, converted to MoonInertial once.
class OemTrajectory final : public LnssOrbit {
 public:
  OemTrajectory(std::string name, const scene::OemOrbit& s, const OrbitDynamics& dyn)
      : LnssOrbit(std::move(name)), file_(s.file.string()), traj_(read(s, dyn)) {}

  std::string model() const override { return "CCSDS OEM " + file_ + " (its own interpolation)"; }
  orbit::Trajectory propagate(const Epoch& start, const Epoch& stop, const Duration& step) const override {
    std::vector<orbit::Trajectory::Node> nodes;
    for (const Epoch& e : spanEpochs(start, stop, step)) nodes.push_back({e, traj_.state(e), {}});  // CoverageError outside
    return orbit::Trajectory(FrameId::MoonInertial, std::move(nodes), {}, name());
  }
  PosVel propagateTo(const Epoch& t) const override { return traj_.state(t); }
  Duration nominalPeriod() const override { return twoBodyPeriod(traj_.nodes().front().pv); }

 private:
  static orbit::Trajectory read(const scene::OemOrbit& o, const OrbitDynamics& dyn) {
    const orbit::OemFile f = orbit::readOem(o.file.string());
    std::vector<const orbit::OemSegment*> segs;
    std::string names;
    for (const orbit::OemSegment& seg : f.segments) {
      if (names.find(seg.metadata.object_name) == std::string::npos)
        names += (names.empty() ? "" : ", ") + seg.metadata.object_name;
      if (o.object_name.empty() || seg.metadata.object_name == o.object_name) segs.push_back(&seg);
    }
    if (segs.empty() || (o.object_name.empty() && names.find(',') != std::string::npos)) {
      throw InputError(dyn.scene_file, 0, "lnss.object_name", "one OBJECT_NAME of " + o.file.string() + ": " + names,
                       o.object_name.empty() ? "the file holds several objects" : "got '" + o.object_name + "'");
    }
    // Join the object's segments (in file order) into one MoonInertial table.
    std::vector<orbit::Trajectory::Node> nodes;
    for (const orbit::OemSegment* seg : segs) {
      const orbit::Trajectory t = seg->trajectory();
      for (const auto& n : t.nodes()) {
        const PosVel mci = dyn.frames.convert(n.pv, t.frame(), FrameId::MoonInertial, n.epoch);
        if (!nodes.empty() && !(n.epoch > nodes.back().epoch)) continue;  // overlapping segments
        nodes.push_back({n.epoch, mci, {}});
      }
    }
    return orbit::Trajectory(FrameId::MoonInertial, std::move(nodes), {}, o.file.string());
  }
  std::string file_;
  orbit::Trajectory traj_;
};

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

}  // namespace

PosVel keplerianToMoonInertial(const scene::KeplerianOrbit& o, const FrameService& frames) {
  const orbit::KeplerElements k{o.semi_major_axis_m, o.eccentricity, o.inclination_rad,
                                o.raan_rad,          o.arg_periapsis_rad, o.mean_anomaly_rad};
  const PosVel in_plane = orbit::keplerToCartesian(k, constants::kMoonGm_m3ps2);
  // Elements refer to the reference frame's axes frozen at the epoch (an inertial frame).
  const Eigen::Matrix3d R = frames.rotation(o.frame, FrameId::MoonInertial, o.epoch);
  return {R * in_plane.position_m, R * in_plane.velocity_mps};
}

std::unique_ptr<const LnssOrbit> makeLnssOrbit(const scene::LnssSatellite& sat, const OrbitDynamics& dyn) {
  return std::visit(
      Overloaded{
          [&](const scene::KeplerianOrbit& k) -> std::unique_ptr<const LnssOrbit> {
            return std::make_unique<PropagatedOrbit>(sat.name, keplerianToMoonInertial(k, dyn.frames), k.epoch, dyn);
          },
          [&](const scene::CartesianOrbit& c) -> std::unique_ptr<const LnssOrbit> {
            const PosVel x0 = dyn.frames.convert(PosVel{c.position_m, c.velocity_mps}, c.frame, FrameId::MoonInertial, c.epoch);
            return std::make_unique<PropagatedOrbit>(sat.name, x0, c.epoch, dyn);
          },
          [&](const scene::NrhoOrbit& n) -> std::unique_ptr<const LnssOrbit> {
            return std::make_unique<DesignedNrho>(sat.name, n, dyn);
          },
          [&](const scene::OemOrbit& o) -> std::unique_ptr<const LnssOrbit> {
            return std::make_unique<OemTrajectory>(sat.name, o, dyn);
          },
      },
      sat.orbit);
}

}  // namespace lnss::pipeline
