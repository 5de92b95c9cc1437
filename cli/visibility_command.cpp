// `lnss visibility`: the access timeline, the measurement schedule and the metrics of one
// LNSS satellite of a scene (docs/schedule-format.md, DESIGN.md contract).
#include <chrono>
#include <iostream>

#include "lnss/context/context.hpp"
#include "lnss/core/error.hpp"
#include "lnss/scene/scene.hpp"
#include "lnss/visibility/visibility.hpp"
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
    c->add_option("--data-dir", data_dirs_, "extra folders to resolve the scene's relative paths");
    return c;
  }

  int run() override {
    const auto t_start = std::chrono::steady_clock::now();
    scene::SceneSettings s = scene::loadScene(scene_, {data_dirs_.begin(), data_dirs_.end()});
    if (duration_days_ > 0) s.scenario.duration = Duration::days(duration_days_);
    if (step_s_ > 0) s.scenario.step = Duration::seconds(step_s_);
    const scene::LnssOrbitSettings* orbit = nullptr;
    if (!satellite_.empty()) {
      orbit = s.findLnss(satellite_);
      if (!orbit) throw UsageError("--satellite " + satellite_ + ": not an LNSS satellite of " + scene_);
    } else if (s.lnss.empty()) {
      throw InputError(scene_, 0, "lnss", "at least one [[lnss]] satellite", "the scene has none");
    } else if (s.lnss.size() == 1) {
      orbit = &s.lnss.front();
    } else {
      std::string names;
      for (const auto& o : s.lnss) names += (names.empty() ? "" : ", ") + o.name;
      throw UsageError(scene_ + " has " + std::to_string(s.lnss.size()) + " LNSS satellites (" + names +
                       "): choose one with --satellite");
    }
    const Context ctx(s);
    const Epoch start = s.scenario.start, stop = start + s.scenario.duration;
    const auto t_prop = std::chrono::steady_clock::now();
    const orbit::Trajectory traj = ctx.lnssTrajectory(*orbit, start, stop, s.propagation.output_step);
    const double propagation_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_prop).count();
    const Context::OcclusionEngine engine = engine_ == "analytic" ? Context::OcclusionEngine::Analytic
                                            : engine_ == "cgal"   ? Context::OcclusionEngine::Cgal
                                                                  : Context::OcclusionEngine::Embree;
    auto occ = ctx.makeOccluder(engine);
    // GPS, Moon, Sun and attitude tables once, for the nominal run and every sensitivity run.
    const auto t_tab = std::chrono::steady_clock::now();
    const auto env = std::make_shared<const visibility::EnvironmentTables>(ctx, start, stop);
    const double tables_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_tab).count();
    auto runOnce = [&](double offset_db) {
      visibility::VisibilitySettings vs;
      vs.power_offset_db = power_offset_db_ + offset_db;
      visibility::VisibilityModel model(env, traj, ctx.linkBudget(), vs);
      visibility::Timeline tl = visibility::computeTimeline(model, *occ, s.scenario.step.toSeconds(), s.scenario.duration.toSeconds());
      tl.times.tables_s = tables_s;
      return tl;
    };
    const visibility::Timeline tl = runOnce(0.0);
    nlohmann::json prov = ctx.provenance();
    prov["satellite"] = orbit->name;
    prov["occlusion_engine"] = std::string(occ->name());
    prov["tx_power_offset_db"] = power_offset_db_;
    prov["lnss_propagation_s"] = propagation_s;
    nlohmann::json extra = nlohmann::json::object();
    for (double d : sensitivity_db_) {
      const visibility::Timeline t2 = runOnce(d);
      nlohmann::json j = visibility::summaryJson(t2);
      j.erase("stage_times_s");
      extra[std::to_string(d)] = j;
    }
    const auto t_out = std::chrono::steady_clock::now();
    nlohmann::json summary = visibility::writeOutputs(tl, out_, prov);
    if (!sensitivity_db_.empty()) {
      summary["sensitivity_by_power_offset_db"] = extra;
      visibility::writeSummary(summary, out_);
    }
    summary["stage_times_s"]["output"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_out).count();
    summary["stage_times_s"]["tables"] = tl.times.tables_s;
    summary["stage_times_s"]["total_command"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    visibility::writeSummary(summary, out_);
    nlohmann::json brief = {{"satellite", orbit->name},
                            {"visible_ge1_percent", summary["visible_ge1_percent"]},
                            {"visible_ge4_percent", summary["visible_ge4_percent"]},
                            {"max_ecop_s", summary["max_ecop_s"]},
                            {"out", out_}};
    std::cout << brief.dump(2) << "\n";
    return 0;
  }

 private:
  std::string scene_, out_, satellite_, engine_ = "embree";
  double power_offset_db_ = 0.0, duration_days_ = 0.0, step_s_ = 0.0;
  std::vector<double> sensitivity_db_;
  std::vector<std::string> data_dirs_;
};

}  // namespace

std::unique_ptr<Subcommand> makeVisibilityCommand() { return std::make_unique<VisibilityCommand>(); }

}  // namespace lnss::cli
