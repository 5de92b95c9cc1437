// `lnss study`: the paper's whole case study (orbits x clocks x update rates x seeds) into one
// folder, on local cores and, under mpirun, across ranks (each rank takes whole orbits, so
// geometry is still computed once per orbit; rank 0 merges).
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <thread>

#include "lnss/core/atomic_file.hpp"
#include "lnss/core/error.hpp"
#include "lnss/czml/czml.hpp"
#include "lnss/scene/scene.hpp"
#include "lnss/render/views.hpp"
#include "lnss/study/study.hpp"
#include "mpi.hpp"
#include "subcommand.hpp"

namespace lnss::cli {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

// Cases done / total, rate and time left: a bar on a terminal, plain lines otherwise.
class Progress {
 public:
  Progress(bool quiet, bool tty) : quiet_(quiet), tty_(tty), t0_(std::chrono::steady_clock::now()) {}
  void operator()(std::size_t done, std::size_t total, const std::string& what) {
    if (quiet_) return;
    std::lock_guard<std::mutex> g(m_);
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    const double rate = el > 0 ? static_cast<double>(done) / el : 0.0;
    const double left = rate > 0 ? static_cast<double>(total - done) / rate : 0.0;
    if (tty_) {
      const int w = 30, fill = total ? static_cast<int>(w * done / total) : w;
      std::fprintf(stderr, "\r[%s%s] %zu/%zu cases  %.1f/s  %.0f s left  ", std::string(fill, '#').c_str(),
                   std::string(w - fill, '-').c_str(), done, total, rate, left);
      if (done == total) std::fprintf(stderr, "\n");
    } else if (done == total || done % std::max<std::size_t>(1, total / 20) == 0 || what.find("FAILED") != std::string::npos) {
      std::fprintf(stderr, "lnss study: %zu/%zu cases, last %s (%.1f s)\n", done, total, what.c_str(), el);
    }
    std::fflush(stderr);
  }

 private:
  bool quiet_, tty_;
  std::chrono::steady_clock::time_point t0_;
  std::mutex m_;
};

fs::path defaultScene() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  for (const fs::path& p : {fs::path("scenes/paper.toml"), exe.parent_path() / "../../scenes/paper.toml",
                            fs::path(LNSS_SOURCE_DIR) / "scenes/paper.toml"})
    if (fs::exists(p)) return fs::weakly_canonical(p);
  throw UsageError("no --scene given and scenes/paper.toml not found (run from the repository or give --scene)");
}

// DIR/viewer: scene.czml of the study's orbits over its first day (or its whole span if
// shorter), the viewer page, the textures and CesiumJS (hard links to web/node_modules where the
// file system allows: no space used; else a 12 MB copy). Without the npm build the page and
// CZML are still written, and a warning says how to install it.
void writeStudyViewer(const scene::SceneSettings& s, study::StudyRunner& runner, const fs::path& dir) {
  pipeline::RunSpan span = pipeline::RunSpan::of(s);
  if (Duration::days(1.0) < span.duration) span.duration = Duration::days(1.0);
  czml::ExportSettings es;
  es.satellites = runner.orbitNames();
  // The study's own tables, occluder and orbits (the first day of its span): the viewer shows
  // what the study ran, without a second geometry or propagation.
  es.geometry = runner.geometry();
  es.trajectories = &runner.trajectories();
  const czml::Export e = czml::exportScene(runner.environment(), runner.bodies(), span, es);
  czml::writeCzml(e.document, dir);
  if (!czml::writeViewer(dir, czml::findViewerAssets(LNSS_SOURCE_DIR),
                         {render::kDefaultMoonTexture, render::kDefaultEarthTexture}, /*require_cesium=*/false))
    std::cerr << "lnss study: viewer/ has no CesiumJS (run `npm ci --prefix web`, or bash scripts/setup.sh deps)\n";
}

class StudyCommand final : public Subcommand {
 public:
  CLI::App* add(CLI::App& app) override {
    CLI::App* c = app.add_subcommand(
        "study",
        "Run the case study: for every LNSS orbit x clock x update rate m x seed, propagate, build the "
        "visibility timeline (once per orbit), run the timing filter; write DIR/results.json, tables.md, "
        "plots/, report.html, cases/ and visibility/. Under mpirun the orbits are split over the ranks.");
    c->add_option("--scene", scene_, "scene file (default: scenes/paper.toml)");
    c->add_option("--out", out_, "output folder (created)")->required();
    c->add_option("--jobs", jobs_, "worker threads per process (default: all cores)")->check(CLI::NonNegativeNumber);
    c->add_flag("--quiet", quiet_, "no progress output");
    c->add_flag("--resume", resume_, "skip the cases already finished in DIR (same scene and settings)");
    c->add_option("--orbits", orbits_, "LNSS satellites to run (default: all of the scene)");
    c->add_option("--clocks", clocks_, "clocks (default: CSAC MAC PRS-10 RAFS DSAC)");
    c->add_option("--m", m_, "update-rate multiples (default: 1 5 30 60)");
    c->add_option("--seeds", seeds_, "Monte Carlo runs per case (default 1)")->check(CLI::PositiveNumber);
    c->add_option("--seed", seed_, "first seed (default 1)");
    c->add_option("--truth", truth_, "true clock: paper (constant drift, default) or stochastic")
        ->check(CLI::IsMember({"paper", "stochastic"}));
    c->add_option("--duration-days", duration_days_, "span [days] (default: the scene's)")->check(CLI::PositiveNumber);
    c->add_flag("--schedules", schedules_, "also write visibility/<orbit>/schedule.csv (~160 MB per orbit)");
    c->add_flag("--no-plots", no_plots_, "skip the figures and the report");
    c->add_option("--error-model", error_model_,
                  "simulated errors: paper (all white), gps, ephemeris, relativity-ignored, realistic "
                  "(default: the scene's [error_model]; scenes/paper.toml: realistic)");
    c->add_flag("--no-reconcile", no_reconcile_,
                "skip the reconciliation cases (every named error model at m = 5, first seed)");
    c->add_flag("--navigate", navigate_,
                "also determine each orbit from Earth-GNSS per clock (lnss navigate, one run) and run the timing "
                "filter at m = 5 with that ephemeris error in place of the assumed 3 m (results.json navigation)");
    c->add_option("--data-dir", data_dirs_, "extra folders to resolve the scene's relative paths");
    return c;
  }

  int run() override {
    const auto t0 = std::chrono::steady_clock::now();
    Mpi mpi;
    scene::SceneSettings s = scene::loadScene(scene_.empty() ? defaultScene() : fs::path(scene_),
                                              {data_dirs_.begin(), data_dirs_.end()});
    if (duration_days_ > 0) s.scenario.duration = Duration::days(duration_days_);
    study::StudySettings st;
    st.out = out_;
    st.orbits = orbits_;
    st.clocks = clocks_;
    if (!m_.empty()) st.m = m_;
    st.seeds = seeds_;
    st.seed = seed_;
    st.truth = truth_ == "stochastic" ? timing::TruthModel::Stochastic : timing::TruthModel::Paper;
    st.jobs = jobs_;
    st.resume = resume_;
    st.write_schedules = schedules_;
    st.plots = !no_plots_;
    st.error_model = error_model_;
    st.reconcile = !no_reconcile_;
    st.navigate = navigate_;
    Progress progress(quiet_ || mpi.rank != 0, isatty(STDERR_FILENO) != 0);
    study::StudyRunner runner(s, st, [&](std::size_t d, std::size_t n, const std::string& w) { progress(d, n, w); });
    std::vector<std::string> mine;
    for (std::size_t i = 0; i < runner.orbitNames().size(); ++i)
      if (static_cast<int>(i % static_cast<std::size_t>(mpi.size)) == mpi.rank) mine.push_back(runner.orbitNames()[i]);
    // The study's pictures (lnss render, in renders/) and the 3D viewer over the first day (lnss
    // export --viewer's files, in viewer/) start on rank 0 as soon as its orbits have their
    // trajectories, beside the last filter runs and then finish()'s gnuplot children: the
    // renders are the report stage's longest part, and after the figures they ran alone.
    std::thread renders, viewer;
    double renders_s = 0.0;
    std::once_flag pictures_started;
    const auto startPictures = [&] {
      if (no_plots_ || mpi.rank != 0) return;
      std::call_once(pictures_started, [&] {
        renders = std::thread([&] {
          const auto tr = std::chrono::steady_clock::now();
          try {  // pictures never cost the study its results (each failing one is already reported)
            render::writeStudyRenders(s, orbits_, fs::path(out_) / "renders", 1280, 720, &runner.environment(),
                                      &runner.bodies(), &runner.trajectories(), runner.occluder());
          } catch (const std::exception& e) {
            std::cerr << "lnss study: renders not drawn: " << e.what() << "\n";
          }
          renders_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - tr).count();
        });
        viewer = std::thread([&] {
          try {
            writeStudyViewer(s, runner, fs::path(out_) / "viewer");
          } catch (const std::exception& e) {
            std::cerr << "lnss study: 3D viewer not written: " << e.what() << "\n";
          }
        });
      });
    };
    const auto join = [&] {
      if (renders.joinable()) renders.join();
      if (viewer.joinable()) viewer.join();
    };
    json results;
    std::chrono::steady_clock::time_point tf;
    try {
      const std::vector<json> records = runner.runOrbits(mine, startPictures);
      const std::vector<std::string> parts = mpi.gather(json(records).dump());
      if (mpi.rank != 0) return 0;
      std::vector<json> all;
      for (const std::string& p : parts)
        for (const json& r : json::parse(p)) all.push_back(r);
      tf = std::chrono::steady_clock::now();
      startPictures();  // every case resumed: no orbit ran
      results = runner.finish(all, join);
    } catch (...) {
      join();
      throw;
    }
    join();
    const double report_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - tf).count();
    json stages = runner.stageTimes();
    stages["renders_s"] = renders_s;  // concurrent with plots_s
    json log = {{"ranks", mpi.size}, {"stage_times_rank0_s", stages}, {"report_s", report_s},
                {"wall_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()}};
    writeFileAtomically(fs::path(out_) / "study_log.json", log.dump(2) + "\n");
    if (!quiet_)
      std::cout << json{{"out", out_}, {"cases", results["cases"].size()}, {"failures", results["failures"].size()},
                        {"wall_s", log["wall_s"]}}.dump(2)
                << "\n";
    return results["failures"].empty() ? 0 : 1;
  }

 private:
  std::string scene_, out_, truth_ = "paper";
  int jobs_ = 0, seeds_ = 1;
  std::uint64_t seed_ = 1;
  bool quiet_ = false, resume_ = false, schedules_ = false, no_plots_ = false, no_reconcile_ = false, navigate_ = false;
  std::string error_model_;
  double duration_days_ = 0.0;
  std::vector<std::string> orbits_, clocks_, data_dirs_;
  std::vector<int> m_;
};

}  // namespace

std::unique_ptr<Subcommand> makeStudyCommand() { return std::make_unique<StudyCommand>(); }

}  // namespace lnss::cli
