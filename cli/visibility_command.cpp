// `lnss visibility`: the access timeline, the measurement schedule and the metrics of one
// LNSS satellite of a scene (docs/schedule-format.md, DESIGN.md contract).
#include <chrono>
#include <iostream>

#include "lnss/core/error.hpp"
#include "lnss/pipeline/observe.hpp"
#include "lnss/scene/scene.hpp"
#include "subcommand.hpp"

namespace lnss::cli {
namespace {

class VisibilityCommand final : public Subcommand {
 public:
  CLI::App* add(CLI::App& app) override {
    CLI::App* c = app.add_subcommand(
        "visibility",
        "Lines of sight from every GPS satellite to one LNSS satellite over the scene's span: "
        "blocking by the Earth and Moon, C/N0, the tracking rule, event-exact access intervals. "
        "Writes DIR/summary.json, DIR/schedule.csv (docs/schedule-format.md), DIR/intervals.csv "
        "and DIR/timeline.csv.");
    c->add_option("--scene", scene_, "scene file (TOML)")->required();
    c->add_option("--out", out_, "output folder (created; files written atomically)")->required();
    c->add_option("--satellite", satellite_, "the LNSS satellite (needed when the scene has several)");
    c->add_option("--engine", engine_, "line-of-sight engine: embree (default, hybrid double/float), analytic, cgal")
        ->check(CLI::IsMember({"embree", "analytic", "cgal"}));
    c->add_option("--power-offset-db", power_offset_db_, "shift every GPS transmit power [dB]");
    c->add_option("--sensitivity-db", sensitivity_db_,
                  "also report every metric for these transmit-power offsets [dB] (e.g. -2 2)");
    c->add_option("--duration-days", duration_days_, "span [days] (default: the scene's)")->check(CLI::PositiveNumber);
    c->add_option("--step-s", step_s_, "grid step [s] (default: the scene's)")->check(CLI::PositiveNumber);
    c->add_option("--format", format_,
                  "csv (default: schedule.csv, intervals.csv, timeline.csv), hdf5 (one columnar DIR/observation.h5 "
                  "for numpy, pandas, MATLAB), hdf5-deflate (the same, shuffled and deflated: half the size, slower) or both "
                  "(csv and hdf5)")
        ->check(CLI::IsMember({"csv", "hdf5", "hdf5-deflate", "both"}));
    c->add_flag("--no-schedule", no_schedule_,
                "leave out schedule.csv (and the HDF5 /schedule): the lines are not kept, only the metrics, "
                "intervals and per-epoch counts (a 1 s grid of 61 days has ~80 M schedule rows)");
    c->add_option("--data-dir", data_dirs_, "extra folders to resolve the scene's relative paths");
    return c;
  }

  int run() override {
    const auto t_start = std::chrono::steady_clock::now();
    scene::SceneSettings s = scene::loadScene(scene_, {data_dirs_.begin(), data_dirs_.end()});
    if (duration_days_ > 0) s.scenario.duration = Duration::days(duration_days_);
    if (step_s_ > 0) s.scenario.step = Duration::seconds(step_s_);
    const std::string name = chooseLnss(s, satellite_, scene_);
    const pipeline::Environment env(s);
    const pipeline::RunSpan span = pipeline::RunSpan::of(s);
    const auto t_prop = std::chrono::steady_clock::now();
    const orbit::Trajectory traj = pipeline::propagateOver(env.lnss(name), s, span);
    const double propagation_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_prop).count();
    // GPS, Moon, Sun and attitude tables once, for the nominal run and every sensitivity run.
    const pipeline::BodyShapes bodies = pipeline::buildBodyShapes(s);
    const pipeline::SharedGeometry geo =
        pipeline::prepareGeometry(env, bodies, pipeline::occlusionEngineFromString(engine_), span);
    const visibility::TimelineRows rows = no_schedule_ ? visibility::TimelineRows::None : visibility::TimelineRows::Unblocked;
    const pipeline::Observation obs = pipeline::observe(env, geo, name, traj, span, {power_offset_db_, rows});
    nlohmann::json extra = {{"provenance", env.provenance()}, {"stage_times_s", {{"propagation", propagation_s}}}};
    extra["provenance"]["shapes"] = bodies.provenance();
    for (double d : sensitivity_db_) {
      // Only the summary of a sensitivity run is kept: no rows.
      nlohmann::json j = pipeline::observe(env, geo, name, traj, span, {power_offset_db_ + d, visibility::TimelineRows::None}).toJson();
      j.erase("stage_times_s");
      extra["sensitivity_by_power_offset_db"][std::to_string(d)] = j;
    }
    extra["stage_times_s"]["total_command"] =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    const pipeline::ObservationFiles files = format_ == "hdf5"           ? pipeline::ObservationFiles::Hdf5
                                             : format_ == "hdf5-deflate" ? pipeline::ObservationFiles::Hdf5Compressed
                                             : format_ == "both"         ? pipeline::ObservationFiles::CsvAndHdf5
                                                                         : pipeline::ObservationFiles::Csv;
    const nlohmann::json summary = pipeline::writeObservation(obs, out_, /*with_schedule=*/!no_schedule_, extra, files);
    std::cout << nlohmann::json{{"satellite", name},
                                {"visible_ge1_percent", summary["visible_ge1_percent"]},
                                {"visible_ge4_percent", summary["visible_ge4_percent"]},
                                {"max_ecop_s", summary["max_ecop_s"]},
                                {"out", out_}}
                     .dump(2)
              << "\n";
    return 0;
  }

 private:
  std::string scene_, out_, satellite_, engine_ = "embree", format_ = "csv";
  double power_offset_db_ = 0.0, duration_days_ = 0.0, step_s_ = 0.0;
  std::vector<double> sensitivity_db_;
  std::vector<std::string> data_dirs_;
  bool no_schedule_ = false;
};

}  // namespace

std::unique_ptr<Subcommand> makeVisibilityCommand() { return std::make_unique<VisibilityCommand>(); }

}  // namespace lnss::cli
