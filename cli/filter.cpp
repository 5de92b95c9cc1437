// `lnss filter`: the timing Kalman filter over a measurement schedule (DESIGN.md contract).
//
//   lnss filter --schedule out/elfo/schedule.csv --clock CSAC --m 5 --out out/elfo-csac-m5
//
// Reads the schedule (lnss-schedule/3, /2 or /1, strict), runs the filter (and a Monte Carlo with
// --runs N), and writes DIR/summary.json and DIR/timeseries.csv, each atomically, only after
// everything has been computed: a bad input leaves DIR as it was.
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "lnss/core/atomic_file.hpp"
#include "lnss/core/error.hpp"
#include "lnss/pipeline/estimate.hpp"
#include "lnss/timing/clock.hpp"
#include "subcommand.hpp"

namespace lnss::cli {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;
using namespace lnss::timing;

class FilterCommand : public Subcommand {
 public:
  CLI::App* add(CLI::App& app) override {
    CLI::App* c = app.add_subcommand(
        "filter",
        "Run the timing Kalman filter (two-state clock, T_pred time updates, measurement updates "
        "every m steps with the satellites visible then) over a measurement schedule; write "
        "DIR/summary.json (rms_bias_us, rms_drift_ns_per_s, lunar_uere_m, ...) and "
        "DIR/timeseries.csv.");
    c->add_option("--schedule", schedule_, "schedule.csv of `lnss visibility` (lnss-schedule/3, /2 or /1)")->required();
    c->add_option("--clock", clock_, "clock name: CSAC, MAC, PRS-10, RAFS, DSAC, or one of --clocks")->required();
    c->add_option("--m", m_, "measurement update every m time updates (T_meas = m T_pred), m >= 1")->required();
    c->add_option("--out", out_, "output folder (created)")->required();
    c->add_option("--seed", seed_, "seed of the first run (run i uses seed + i; default 1)");
    c->add_option("--runs", runs_, "Monte Carlo runs (default 1)")->check(CLI::Range(1, 100000));
    c->add_option("--true-clock", truth_, "true clock: paper (constant drift, default) or stochastic")
        ->check(CLI::IsMember({"paper", "stochastic"}));
    c->add_option("--clocks", clocks_file_, "TOML clock table ([[clocks]] name, h0, h_m1, h_m2, tdev_per_day_s) "
                                            "to choose --clock from instead of the built-ins");
    c->add_option("--duration-s", duration_s_, "span [s] (default: duration_s of summary.json beside the "
                                               "schedule, else the last row's t_s)")->check(CLI::PositiveNumber);
    c->add_option("--step-s", step_s_, "T_pred [s] (default 60)")->check(CLI::PositiveNumber);
    c->add_option("--eph-sigma-m", ms_.eph_sigma_m, "LNSS ephemeris error for position aiding [m] (default 3)");
    c->add_option("--sis-sigma-m", ms_.sis_range_sigma_m, "GPS signal-in-space range error [m] (default 1)");
    c->add_option("--dll-bandwidth-hz", ms_.dll_bandwidth_hz, "DLL noise bandwidth [Hz] (default 0.25)");
    c->add_option("--dll-spacing-chips", ms_.dll_spacing_chips, "early-late spacing [chip] (default 0.5)");
    c->add_option("--fll-bandwidth-hz", ms_.fll_bandwidth_hz, "FLL noise bandwidth [Hz] (default 1)");
    c->add_option("--series-every", series_every_, "write every k-th step to timeseries.csv (default 1: all)")
        ->check(CLI::PositiveNumber);
    c->add_flag("--no-range-rate", no_rate_, "use pseudorange residuals only");
    c->add_option("--error-model", error_model_,
                  "simulated errors: paper (all white), gps, ephemeris, relativity-ignored, realistic (default; paper with "
                  "--eph-common; "
                  "a schedule file has no lines of sight or relativistic terms: the LNSS position error is "
                  "projected on one common axis and relativity has nothing to add)");
    c->add_option("--correlated-handling", handling_,
                  "how the filter carries the correlated errors: consider (Schmidt-Kalman, default) or white");
    c->add_option("--clock-states", clock_states_, "2 (bias, drift; default) or 3 (+ drift rate)");
    c->add_flag("--eph-common", ms_.eph_common_to_all_satellites,
                "one LNSS ephemeris error per epoch shared by all satellites (R = D + s_eph^2 1 1^T) "
                "instead of the paper's diagonal R");
    app_ = c;
    return c;
  }

  int run() override {
    pipeline::FilterOptions o;
    o.clock = clock_;
    o.clocks_file = clocks_file_;
    o.m = m_;
    o.seed = seed_;
    o.runs = runs_;
    o.true_clock = truth_;
    o.error_model = error_model_;
    o.correlated_handling = handling_;
    o.clock_states = clock_states_;
    o.step_s = step_s_;
    o.measurement = ms_;
    o.measurement.use_range_rate = !no_rate_;
    const pipeline::EstimateSettings es = pipeline::estimateSettingsOf(o);
    const ClockModel clock = pipeline::clockOf(o);
    const pipeline::PlannedSchedule in = pipeline::readPlan(schedule_, duration_s_, es.t_pred_s);
    const pipeline::Estimate e = pipeline::estimate(in.plan, clock, es);
    const json s = pipeline::filterSummary(e, in, o, static_cast<std::size_t>(series_every_));
    const fs::path out(out_);
    fs::create_directories(out);
    writeFileAtomically(out / "timeseries.csv", e.timeseriesCsv(static_cast<std::size_t>(series_every_)));
    writeFileAtomically(out / "summary.json", s.dump(2) + "\n");
    std::cerr << "lnss filter: " << clock.name << ", m = " << m_ << ", " << e.steps << " steps, " << runs_
              << " run(s): RMS bias " << s["rms_bias_us"].get<double>() << " us, lunar UERE "
              << s["lunar_uere_m"].get<double>() << " m -> " << out.string() << "\n";
    return 0;
  }

 private:
  CLI::App* app_ = nullptr;
  std::string schedule_, clock_, out_, truth_ = "paper", clocks_file_;
  int m_ = 0;
  std::uint64_t seed_ = 1;
  int runs_ = 1;
  int series_every_ = 1;
  double duration_s_ = 0.0, step_s_ = 0.0;
  bool no_rate_ = false;
  std::string error_model_, handling_ = "consider";
  int clock_states_ = 2;
  MeasurementSettings ms_;
};

}  // namespace

std::unique_ptr<Subcommand> makeFilterCommand() { return std::make_unique<FilterCommand>(); }

}  // namespace lnss::cli
