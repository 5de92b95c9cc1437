#include "lnss/study/study.hpp"
#include "lnss/pipeline/navigate.hpp"
#include "lnss/pipeline/coverage.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include "lnss/core/atomic_file.hpp"
#include "lnss/core/error.hpp"
#include "lnss/core/read_file.hpp"
#include "lnss/core/units.hpp"
#include "lnss/study/report.hpp"
#include "lnss/pipeline/body_shapes.hpp"
#include "lnss/pipeline/estimate.hpp"
#include "lnss/pipeline/observe.hpp"
#include "lnss/pipeline/proper_time.hpp"

namespace lnss::study {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// The keys of a case record taken from the estimate's record (pipeline::Estimate::toJson).
constexpr const char* kEstimateKeys[] = {"rms_bias_us", "rms_drift_ns_per_s", "lunar_uere_m", "rms_bias_m",
                                         "max_abs_bias_us", "mean_nees", "updates", "measurements"};

}  // namespace

std::string CaseKey::id() const {
  return orbit + "_" + clock + "_m" + std::to_string(m) + "_s" + std::to_string(seed) + (errors.empty() ? "" : "_" + errors) +
         (gps_only ? "_gps-only" : "") + (navigated ? "_nav" : "");
}

void StudySettings::validate(const scene::SceneSettings& scene) const {
  std::vector<InputError> e;
  const std::string f = "study settings";
  if (out.empty()) e.emplace_back(f, 0, "--out", "an output folder");
  for (const std::string& o : orbits)
    if (!scene.findLnss(o)) e.emplace_back(f, 0, "--orbits", "LNSS satellites of " + scene.file.string(), "'" + o + "' is not one");
  // Checked against the built-in list (builtinClock() itself throws a UsageError, which the
  // combined report would not collect).
  std::string known;
  for (const timing::ClockModel& k : timing::builtinClocks()) known += (known.empty() ? "" : ", ") + k.name;
  for (const std::string& c : clocks) {
    const auto& all = timing::builtinClocks();
    if (std::none_of(all.begin(), all.end(), [&](const timing::ClockModel& k) { return k.name == c; }))
      e.emplace_back(f, 0, "--clocks", "clock names " + known, "'" + c + "' is unknown");
  }
  if (m.empty()) e.emplace_back(f, 0, "--m", "at least one update-rate multiple");
  if (!error_model.empty()) {
    const auto& names = timing::namedErrorModels();
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
    if (std::find(names.begin(), names.end(), error_model) == names.end())
      e.emplace_back(f, 0, "--error-model", "one of " + list, "got '" + error_model + "'");
  }
  for (int k : m)
    if (k < 1) e.emplace_back(f, 0, "--m", "multiples m >= 1", "got " + std::to_string(k));
  if (seeds < 1) e.emplace_back(f, 0, "--seeds", "at least one seed");
  if (jobs < 0) e.emplace_back(f, 0, "--jobs", "a thread count >= 0");
  if (scene.lnss.empty()) e.emplace_back(scene.file.string(), 0, "lnss", "at least one [[lnss]] satellite", "none");
  if (!e.empty()) throw InputError::combine(e);
}

struct StudyRunner::Impl {
  scene::SceneSettings scene;
  StudySettings st;
  ProgressFn progress;
  std::unique_ptr<pipeline::Environment> env;
  std::optional<pipeline::BodyShapes> bodies;  //!< built with the shared geometry
  std::vector<timing::ClockModel> clocks;
  timing::ErrorModel errors;  //!< of the study's cases (the scene's, or --error-model)
  json fingerprint;
  std::atomic<std::size_t> done{0};
  std::mutex mutex;
  double tables_s = 0, propagation_s = 0, visibility_s = 0, proper_time_s = 0, filter_s = 0, output_s = 0, plots_s = 0,
         navigation_s = 0;
  std::map<std::string, orbit::Trajectory> tracks;  //!< kept for the renders (st.plots)

  fs::path casePath(const CaseKey& k) const { return st.out / "cases" / (k.id() + ".json"); }
  bool hasUsers() const { return !scene.users.empty() || scene.user_grid.enabled; }
  std::optional<pipeline::CoverageResult> coverage;  //!< the scene's users (finish)

  /*! The scene's users served by its LNSS satellites, each satellite's UERE the study's own
   *  (the aggregate of [coverage] clock at [coverage] m; a timing run where the study has no
   *  such case). Trajectories this process did not propagate (MPI) are propagated here. */
  json runCoverage(const json& aggregates) {
    const pipeline::RunSpan span = pipeline::RunSpan::of(scene);
    if (!geometry) {
      if (!bodies) bodies = pipeline::buildBodyShapes(scene);
      geometry = pipeline::prepareGeometry(*env, *bodies, pipeline::OcclusionEngine::Embree, span);
    }
    std::vector<std::pair<std::string, orbit::Trajectory>> trajs;
    std::vector<double> uere;
    for (const auto& o : scene.lnss) {
      auto t = tracks.find(o.name);
      trajs.emplace_back(o.name, t != tracks.end() ? t->second : pipeline::propagateOver(env->lnss(o.name), scene, span));
      double u = -1.0;
      for (const json& a : aggregates)
        if (a.at("orbit") == o.name && a.at("clock") == scene.coverage.clock && a.at("m") == scene.coverage.m)
          u = a.at("lunar_uere_m").at("mean");
      if (scene.coverage.uere_m) u = *scene.coverage.uere_m;
      if (u < 0.0) u = pipeline::lnssUere(*env, *geometry, span, {trajs.back()}).front();
      uere.push_back(u);
    }
    coverage = pipeline::computeCoverage(*env, *geometry, span, trajs, uere);
    json j = pipeline::writeCoverage(*coverage, st.out / "coverage");
    j.erase("coverage_s");  // results.json holds no timings
    j.erase("terrain_s");
    return j;
  }

  // GPS, Moon, Sun and attitude tables and one Embree occluder: the same for every orbit, built
  // once before the orbits run (not lazily inside the parallel loop: a TBB worker waiting in the
  // build could pick up another orbit and re-enter). The timelines use only the occluder's
  // thread-safe batched query.
  std::optional<pipeline::SharedGeometry> geometry;

  void tick(const std::string& what) {
    const std::size_t d = ++done;
    if (progress) progress(d, total, what);
  }
  std::size_t total = 0;

  // Reads a finished case back if its fingerprint matches (resume).
  bool finished(const CaseKey& k, json& record) const {
    const fs::path p = casePath(k);
    if (!st.resume || !fs::exists(p)) return false;
    try {
      record = json::parse(readFileText(p, "a readable case file"));
    } catch (const json::exception&) {
      return false;  // a damaged case file: run the case again
    } catch (const InputError&) {
      return false;
    }
    return record.value("fingerprint", json()) == fingerprint && !record.contains("error");
  }

  // A navigated case's error model: the study's, with the LNSS position error of the orbit's own
  // navigation solution (its RMS position error spread over 3 axes) in place of the assumed one.
  timing::ErrorModel navigatedErrors(const json& nav) const {
    timing::ErrorModel e = errors;
    if (!e.lnss_position_m.enabled()) e.lnss_position_m = timing::defaultLnssPositionError();
    e.lnss_position_m.sigma = nav.at("rms_position_m").get<double>() / std::sqrt(3.0);
    e.name += "+navigated";
    return e;
  }

  //! The named error model is the study's own (every parameter equal; the name aside).
  bool isStudyModel(const std::string& named) const {
    json a = pipeline::errorModelJson(timing::ErrorModel::named(named)), b = pipeline::errorModelJson(errors);
    a.erase("name");
    b.erase("name");
    return a == b;
  }

  json runCase(const CaseKey& k, const timing::TrackingPlan& plan, const json& vis_all, const fs::path& plot_dir,
               const std::map<std::string, json>& navs = {}) {
    json r = {{"orbit", k.orbit}, {"clock", k.clock}, {"m", k.m}, {"seed", k.seed}, {"fingerprint", fingerprint}};
    // A GPS-only case of a GPS + Galileo scene reads the GPS satellites' own visibility.
    json vis = vis_all;
    if (scene.constellation.galileo) {
      r["systems"] = k.gps_only ? "GPS" : "GPS+Galileo";
      if (k.gps_only) vis.update(vis_all.at("by_system").at("GPS"));
      if (k.gps_only) r["gnss_comparison"] = true;
    }
    try {
      pipeline::EstimateSettings es;
      es.filter.m = k.m;
      es.filter.truth = st.truth;
      es.filter.clock_states = scene.clock_states;
      es.measurement.errors = k.errors.empty() ? errors : timing::ErrorModel::named(k.errors);
      if (k.navigated) {
        const json& nav = navs.at(k.clock);
        es.measurement.errors = navigatedErrors(nav);
        es.filter.uere.ephemeris_sigma_m = nav.at("rms_position_m").get<double>();
        r["navigated"] = true;
        r["navigation"] = {{"rms_position_m", nav.at("rms_position_m")}, {"rms_along_earth_m", nav.at("rms_along_earth_m")},
                           {"rms_across_earth_m", nav.at("rms_across_earth_m")}, {"rms_velocity_mps", nav.at("rms_velocity_mps")},
                           {"rms_clock_bias_us", nav.at("rms_clock_bias_us")}, {"mean_nees", nav.at("mean_nees")},
                           {"seconds_per_run", nav.at("seconds_per_run")}};
      }
      r["error_model"] = es.measurement.errors.name;
      if (!k.errors.empty()) r["reconciliation"] = true;
      const bool series = st.plots && k.m == 5 && k.seed == st.seed && k.errors.empty() && !k.gps_only && !k.navigated;
      es.filter.record_timeseries = series;
      es.seed = k.seed;
      es.t_pred_s = scene.scenario.step.toSeconds();
      const pipeline::Estimate e = pipeline::estimate(plan, timing::findClock(clocks, k.clock), es);
      const json record = e.toJson();
      for (const char* key : kEstimateKeys) r[key] = record.at(key);
      for (const char* key : {"visible_ge1_percent", "visible_ge4_percent", "max_ecop_s", "proper_time_rate_vs_tt_us_per_day",
                              "proper_time_periodic_pp_us", "proper_time_rate_vs_ltc_us_per_day",
                              "proper_time_periodic_pp_vs_ltc_us"})
        r[key] = vis.at(key);
      if (series) writeSeries(plot_dir / ("filter_" + k.orbit + "_" + k.clock + "_m5.dat"), e.result.runs.front().series);
    } catch (const Error& e) {
      r["error"] = e.what();
    } catch (const std::exception& e) {
      r["error"] = std::string("internal: ") + e.what();
    }
    writeFileAtomically(casePath(k), r.dump(2) + "\n");
    return r;
  }

  // The figure's curves as min/max envelopes: each of the four series in 500 bins of equal
  // steps, each bin contributing its minimum and its maximum in time order (about 1000 points a
  // curve, two a pixel column of a panel, every excursion kept), one gnuplot data block per
  // series (report.cpp plots them with `index`). Subsampling every 30th step drew 2900 points a
  // curve and missed the peaks between them; the envelopes draw the extent of every curve in a
  // third of the segments (gnuplot's time per figure: 0.12 -> 0.05 s). The drift blocks start
  // after filterFigureDriftFrom_days (the figure's drift panel), and the 3-sigma blocks carry
  // their negative as a third column, so that the figure plots columns, not expressions.
  static void writeSeries(const fs::path& p, const timing::TimeSeries& s) {
    constexpr std::size_t kBins = 500;
    std::ostringstream o;
    const std::size_t n = s.t_s.size(), per = std::max<std::size_t>(1, (n + kBins - 1) / kBins);
    const double drift_from_days = filterFigureDriftFrom_days(n > 0 ? s.t_s.back() / units::kDay : 0.0);
    o << "# min/max envelopes in 500 bins, time order; blocks (gnuplot index): 0 bias_error_m, 1 bias_3sigma_m, "
         "2 drift_error_mps, 3 drift_3sigma_mps (2 and 3 from t_days > "
      << drift_from_days << "); columns t_days value (3-sigma blocks: t_days value -value)\n";
    const std::vector<double>* series[] = {&s.bias_error_m, &s.bias_3sigma_m, &s.drift_error_mps, &s.drift_3sigma_mps};
    for (std::size_t c = 0; c < 4; ++c) {
      if (c > 0) o << "\n\n";
      const std::vector<double>& v = *series[c];
      const bool sigma = c % 2 == 1, drift = c >= 2;
      const auto point = [&](std::size_t i) {
        const double t_days = s.t_s[i] / units::kDay;
        if (drift && !(t_days > drift_from_days)) return;
        o << t_days << ' ' << v[i];
        if (sigma) o << ' ' << -v[i];
        o << '\n';
      };
      for (std::size_t b0 = 0; b0 < n; b0 += per) {
        const std::size_t b1 = std::min(n, b0 + per);
        const auto [lo, hi] = std::minmax_element(v.begin() + static_cast<std::ptrdiff_t>(b0), v.begin() + static_cast<std::ptrdiff_t>(b1));
        std::size_t i = static_cast<std::size_t>(lo - v.begin()), j = static_cast<std::size_t>(hi - v.begin());
        if (i > j) std::swap(i, j);
        point(i);
        if (j != i) point(j);
      }
    }
    writeFileAtomically(p, o.str());
  }

};

StudyRunner::StudyRunner(const scene::SceneSettings& scene, StudySettings settings, ProgressFn progress)
    : impl_(std::make_unique<Impl>()) {
  settings.validate(scene);
  impl_->scene = scene;
  impl_->st = std::move(settings);
  impl_->progress = std::move(progress);
  impl_->env = std::make_unique<pipeline::Environment>(scene);
  for (const auto& o : scene.lnss)
    if (impl_->st.orbits.empty() || std::find(impl_->st.orbits.begin(), impl_->st.orbits.end(), o.name) != impl_->st.orbits.end())
      orbits_.push_back(o.name);
  std::vector<std::string> clock_names = impl_->st.clocks;
  if (clock_names.empty())
    for (const timing::ClockModel& c : timing::builtinClocks()) clock_names.push_back(c.name);
  for (const std::string& c : clock_names) impl_->clocks.push_back(timing::builtinClock(c));
  for (const std::string& o : orbits_)
    for (const std::string& c : clock_names)
      for (int m : impl_->st.m)
        for (int s = 0; s < impl_->st.seeds; ++s) cases_.push_back({o, c, m, impl_->st.seed + static_cast<std::uint64_t>(s), {}});
  impl_->errors = impl_->st.error_model.empty() ? scene.error_model : timing::ErrorModel::named(impl_->st.error_model);
  if (impl_->st.reconcile) {
    const std::vector<int>& ms = impl_->st.m;
    const int m = std::find(ms.begin(), ms.end(), 5) != ms.end() ? 5 : ms.front();
    for (const std::string& o : orbits_)
      for (const std::string& c : clock_names)
        for (const std::string& e : timing::namedErrorModels()) cases_.push_back({o, c, m, impl_->st.seed, e});
  }
  if (scene.constellation.galileo) {
    const std::vector<int>& ms = impl_->st.m;
    const int m = std::find(ms.begin(), ms.end(), 5) != ms.end() ? 5 : ms.front();
    for (const std::string& o : orbits_)
      for (const std::string& c : clock_names) cases_.push_back({o, c, m, impl_->st.seed, {}, true});
  }
  if (impl_->st.navigate) {
    const std::vector<int>& ms = impl_->st.m;
    const int m = std::find(ms.begin(), ms.end(), 5) != ms.end() ? 5 : ms.front();
    for (const std::string& o : orbits_)
      for (const std::string& c : clock_names) cases_.push_back({o, c, m, impl_->st.seed, {}, false, true});
  }
  impl_->total = cases_.size();
  for (const fs::path& d : {impl_->st.out / "cases", impl_->st.out / "plots" / "data", impl_->st.out / "visibility"}) {
    std::error_code ec;
    fs::create_directories(d, ec);
    if (ec) throw InputError(d.string(), 0, "--out", "a folder that can be created", ec.message());
  }
  impl_->fingerprint = {{"lnss_version", LNSS_VERSION},
                        {"scene_sha256", scene.file.empty() ? std::string() : pipeline::sha256File(scene.file.string())},
                        {"start_utc", scene.scenario.start.toIso8601(TimeScale::UTC, 3)},
                        {"duration_s", scene.scenario.duration.toSeconds()},
                        {"step_s", scene.scenario.step.toSeconds()},
                        {"truth", impl_->st.truth == timing::TruthModel::Paper ? "paper" : "stochastic"},
                        {"error_model", pipeline::errorModelJson(impl_->errors)},
                        {"clock_states", scene.clock_states}};
}

StudyRunner::~StudyRunner() = default;

std::vector<json> StudyRunner::runOrbits(const std::vector<std::string>& orbits, const std::function<void()>& orbits_done) {
  Impl& I = *impl_;
  std::vector<json> records;
  std::mutex rec_mutex;
  const fs::path plot_dir = I.st.out / "plots" / "data";
  // The orbits run in parallel with either backend: SwissEphemeris keeps libswe's state per
  // thread and guards every call (lnss/ephem/ephemeris.hpp), and every ephemeris read of an
  // orbit goes through BodyStateTables built once (force model, proper time, the shared
  // visibility tables): 1 h nodes over the 61 days, ~10^4 libswe calls per orbit (estimate
  // from the node counts), against minutes of propagation and filtering.
  tbb::task_arena arena(I.st.jobs > 0 ? I.st.jobs : tbb::task_arena::automatic);
  tbb::task_group writes;  // the orbits' visibility files, written beside the filter runs
  // Resume: the cases of these orbits already on disk (read once), the rest pending by orbit.
  std::map<std::string, std::vector<CaseKey>> pending_of;
  for (const CaseKey& k : cases_) {
    if (std::find(orbits.begin(), orbits.end(), k.orbit) == orbits.end()) continue;
    json r;
    if (I.finished(k, r)) {
      records.push_back(std::move(r));
      I.tick(k.id() + " (done before)");
    } else {
      pending_of[k.orbit].push_back(k);
    }
  }
  // The orbits still to pass their orbit stage; the last one to pass calls orbits_done.
  std::atomic<std::size_t> orbit_stages_left{pending_of.size()};
  const auto orbitStagePassed = [&] {
    if (orbit_stages_left.fetch_sub(1) == 1 && orbits_done) orbits_done();
  };
  auto one = [&](std::size_t oi) {
    const std::string& name = orbits[oi];
    const auto found = pending_of.find(name);  // read-only here: the orbits run in parallel
    if (found == pending_of.end()) return;
    const std::vector<CaseKey>& pending = found->second;  // never empty (filled by push_back)
    json vis;
    timing::TrackingPlan plan, plan_gps;  // plan_gps: the GPS rows alone (scenes with Galileo)
    std::map<std::string, json> navs;     // --navigate: the orbit's navigation summary per clock
    try {
      const pipeline::RunSpan span = pipeline::RunSpan::of(I.scene);
      auto t0 = std::chrono::steady_clock::now();
      const orbit::Trajectory traj = pipeline::propagateOver(I.env->lnss(name), I.scene, span);
      const double prop = since(t0);
      // Rows of untrackable lines only matter to schedule.csv.
      pipeline::ObserveSettings os;
      os.rows = I.st.write_schedules ? visibility::TimelineRows::Unblocked : visibility::TimelineRows::Trackable;
      const auto observation = std::make_shared<pipeline::Observation>(pipeline::observe(*I.env, *I.geometry, name, traj, span, os));
      const pipeline::Observation& obs = *observation;
      const double visd = obs.visibility_s;
      vis = obs.toJson();
      plan = pipeline::trackingPlanOf(obs.timeline);
      if (I.scene.constellation.galileo) plan_gps = pipeline::trackingPlanOf(obs.timeline, gnss::GnssSystem::Gps);
      // The clock's proper time along this orbit, for the error models that simulate relativity.
      t0 = std::chrono::steady_clock::now();
      relativity::ProperTimeSettings pts;
      pts.step = I.scene.scenario.step;
      const relativity::ProperTimeSeries tau = pipeline::properTimeAlong(I.env->ephemeris(), traj, span, pts);
      pipeline::addClockRelativity(plan, tau);
      if (I.scene.constellation.galileo) pipeline::addClockRelativity(plan_gps, tau);
      vis["proper_time_rate_vs_tt_us_per_day"] = tau.rate_vs_tt_us_per_day;
      vis["proper_time_periodic_pp_us"] = tau.periodic_pp_us;
      vis["proper_time_rate_vs_ltc_us_per_day"] = tau.rate_vs_ltc_us_per_day;
      vis["proper_time_periodic_pp_vs_ltc_us"] = tau.periodic_pp_vs_ltc_us;
      const double ptd = since(t0);
      // Orbit determination per clock, for the navigated cases still to run.
      t0 = std::chrono::steady_clock::now();
      for (const CaseKey& k : pending) {
        if (!k.navigated || navs.count(k.clock)) continue;
        pipeline::NavigateSettings ns;
        ns.seed = I.st.seed;
        ns.nav.clock = timing::findClock(I.clocks, k.clock);
        // The figure's run: the orbit's first clock of the study (its error and 3 sigma over the span).
        const bool figure = I.st.plots && k.clock == I.clocks.front().name;
        ns.nav.record_timeseries = figure;
        ns.nav.settle_s = std::min(ns.nav.settle_s, 0.5 * span.duration.toSeconds());  // short studies: half the span
        ns.nav.measurement.errors = navigation::navigationErrorModel(I.errors);
        const pipeline::Navigation nav = pipeline::navigate(*I.env, *I.geometry, obs, traj, span, ns);
        navs[k.clock] = pipeline::writeNavigation(nav, I.st.out / "navigation" / (name + "_" + k.clock));
        if (figure) writeNavigationPlotData(plot_dir, name, k.clock, nav.result.runs.front().series);
      }
      const double navd = since(t0);
      // The orbit's files are written beside its filter runs, not before them (issue 20): the
      // cases need only the summary's numbers. The writer holds the observation; its rows go
      // first unless schedule.csv wants them (~1.3 GB for 610 days).
      if (!I.st.write_schedules) visibility::Timeline::Rows().swap(observation->timeline.rows);
      writes.run([&I, observation, name, plot_dir] {
        const auto w0 = std::chrono::steady_clock::now();
        pipeline::writeObservation(*observation, I.st.out / "visibility" / name, I.st.write_schedules);
        if (I.st.plots) writeVisibilityPlotData(plot_dir, name, observation->timeline);
        const double outd = since(w0);
        std::lock_guard<std::mutex> g(I.mutex);
        I.output_s += outd;
      });
      std::lock_guard<std::mutex> g(I.mutex);
      I.navigation_s += navd;
      if (I.st.plots || I.hasUsers()) I.tracks.insert_or_assign(name, traj);
      I.propagation_s += prop;
      I.visibility_s += visd;
      I.proper_time_s += ptd;
    } catch (const std::exception& e) {
      // The orbit failed: every pending case of it is reported, the other orbits go on.
      for (const CaseKey& k : pending) {
        json r = {{"orbit", k.orbit}, {"clock", k.clock}, {"m", k.m}, {"seed", k.seed},
                  {"fingerprint", I.fingerprint}, {"error", std::string("orbit stage: ") + e.what()}};
        writeFileAtomically(I.casePath(k), r.dump(2) + "\n");
        std::lock_guard<std::mutex> g(rec_mutex);
        records.push_back(std::move(r));
        I.tick(k.id() + " FAILED");
      }
      orbitStagePassed();
      return;
    }
    orbitStagePassed();
    const auto t0 = std::chrono::steady_clock::now();
    // A reconciliation case whose named model is the study's own repeats a study case run by
    // run (same plan, seed and filter): it takes that record instead of a second run (issue 20;
    // scenes/paper.toml: "realistic", 20 of the 180 runs).
    std::vector<std::ptrdiff_t> same_as(pending.size(), -1);
    for (std::size_t i = 0; i < pending.size(); ++i) {
      const CaseKey& k = pending[i];
      if (k.errors.empty() || !I.isStudyModel(k.errors)) continue;
      for (std::size_t j = 0; j < pending.size(); ++j) {
        const CaseKey& c = pending[j];
        if (c.errors.empty() && !c.gps_only && !c.navigated && c.clock == k.clock && c.m == k.m && c.seed == k.seed)
          same_as[i] = static_cast<std::ptrdiff_t>(j);
      }
    }
    std::vector<json> out(pending.size());
    tbb::parallel_for(std::size_t{0}, pending.size(), [&](std::size_t i) {
      if (same_as[i] >= 0) return;
      out[i] = I.runCase(pending[i], pending[i].gps_only ? plan_gps : plan, vis, plot_dir, navs);
      I.tick(pending[i].id() + (out[i].contains("error") ? " FAILED" : ""));
    });
    for (std::size_t i = 0; i < pending.size(); ++i) {
      if (same_as[i] < 0) continue;
      json r = out[static_cast<std::size_t>(same_as[i])];
      r["error_model"] = pending[i].errors;
      r["reconciliation"] = true;
      writeFileAtomically(I.casePath(pending[i]), r.dump(2) + "\n");
      I.tick(pending[i].id() + (r.contains("error") ? " FAILED" : ""));
      out[i] = std::move(r);
    }
    {
      std::lock_guard<std::mutex> g(I.mutex);
      I.filter_s += since(t0);
    }
    std::lock_guard<std::mutex> g(rec_mutex);
    for (json& r : out) records.push_back(std::move(r));
  };
  arena.execute([&] {
    if (!pending_of.empty() && !I.geometry) {
      if (!I.bodies) I.bodies = pipeline::buildBodyShapes(I.scene);
      I.geometry = pipeline::prepareGeometry(*I.env, *I.bodies, pipeline::OcclusionEngine::Embree, pipeline::RunSpan::of(I.scene));
      I.tables_s += I.geometry->tables_s;
    }
    try {
      tbb::parallel_for(std::size_t{0}, orbits.size(), one);
    } catch (...) {
      writes.wait();  // no write outlives its study
      throw;
    }
    writes.wait();  // rethrows a failed write: the study stops with its message
  });
  return records;
}

const pipeline::Environment& StudyRunner::environment() const { return *impl_->env; }
const shapes::Occluder* StudyRunner::occluder() const {
  return impl_->geometry ? impl_->geometry->occluder.get() : nullptr;
}
const pipeline::SharedGeometry* StudyRunner::geometry() const { return impl_->geometry ? &*impl_->geometry : nullptr; }
const pipeline::BodyShapes& StudyRunner::bodies() {
  if (!impl_->bodies) impl_->bodies = pipeline::buildBodyShapes(impl_->scene);
  return *impl_->bodies;
}
const std::map<std::string, orbit::Trajectory>& StudyRunner::trajectories() const { return impl_->tracks; }

json StudyRunner::stageTimes() const {
  return {{"shared_tables_s", impl_->tables_s}, {"propagation_s", impl_->propagation_s}, {"visibility_s", impl_->visibility_s},
          {"proper_time_s", impl_->proper_time_s}, {"navigation_s", impl_->navigation_s},
          {"filter_s", impl_->filter_s}, {"outputs_s", impl_->output_s}, {"plots_s", impl_->plots_s}};
}

json StudyRunner::finish(const std::vector<json>& records_in, const std::function<void()>& before_report) {
  Impl& I = *impl_;
  std::vector<json> records = records_in;
  auto rank = [&](const json& r) {
    const auto oi = std::find(orbits_.begin(), orbits_.end(), r.at("orbit").get<std::string>()) - orbits_.begin();
    std::size_t ci = 0;
    for (; ci < I.clocks.size(); ++ci)
      if (I.clocks[ci].name == r.at("clock").get<std::string>()) break;
    // Reconciliation records after the study's, in the named models' (cumulative) order.
    const auto& names = timing::namedErrorModels();
    const std::size_t ei = r.value("reconciliation", false)
                               ? 1 + static_cast<std::size_t>(std::find(names.begin(), names.end(), r.value("error_model", "")) - names.begin())
                               : 0;
    const bool cmp = r.value("gnss_comparison", false), navd = r.value("navigated", false);
    return std::make_tuple(ei > 0, cmp, navd, oi, ci, r.at("m").get<int>(), r.at("seed").get<std::uint64_t>(), ei);
  };
  std::sort(records.begin(), records.end(), [&](const json& a, const json& b) { return rank(a) < rank(b); });
  json cases = json::array(), failures = json::array(), reconciliation = json::array(), comparison = json::array(),
       navigated = json::array();
  for (json r : records) {
    r.erase("fingerprint");
    if (r.contains("error")) failures.push_back(r);
    else if (r.value("reconciliation", false)) {
      r.erase("reconciliation");
      reconciliation.push_back(r);
    } else if (r.value("gnss_comparison", false)) {
      r.erase("gnss_comparison");
      comparison.push_back(r);
    } else if (r.value("navigated", false)) {
      r.erase("navigated");
      navigated.push_back(r);
    } else {
      cases.push_back(r);
    }
  }
  json results = {{"lnss_version", LNSS_VERSION},
                  {"scene", I.scene.file.string()},
                  {"scene_sha256", I.fingerprint["scene_sha256"]},
                  {"settings", {{"orbits", orbits_},
                                {"clocks", [&] { json c = json::array(); for (auto& k : I.clocks) c.push_back(k.name); return c; }()},
                                {"m", I.st.m}, {"seeds", I.st.seeds}, {"first_seed", I.st.seed},
                                {"truth", I.fingerprint["truth"]}, {"step_s", I.fingerprint["step_s"]},
                                {"duration_s", I.fingerprint["duration_s"]}, {"start_utc", I.fingerprint["start_utc"]},
                                {"error_model", I.fingerprint["error_model"]}, {"clock_states", I.fingerprint["clock_states"]}}},
                  {"cases", cases},
                  {"reconciliation", reconciliation},
                  {"aggregates", aggregate(cases)},
                  {"failures", failures}};
  if (I.scene.constellation.galileo) results["gnss_comparison"] = comparison;
  if (I.st.navigate) results["navigation"] = navigated;
  if (I.hasUsers()) results["coverage"] = I.runCoverage(results["aggregates"]);
  writeFileAtomically(I.st.out / "results.json", results.dump(2) + "\n");
  writeFileAtomically(I.st.out / "tables.md", tablesMarkdown(results));
  if (I.st.plots) {
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<std::string> plots = makePlots(I.st.out, results);
    if (I.coverage)
      for (const std::string& p : coverageMaps(I.st.out, *I.coverage)) plots.push_back(p);
    I.plots_s = since(t0);
    if (before_report) before_report();
    writeFileAtomically(I.st.out / "report.html", reportHtml(I.st.out, results, I.env->provenance(), plots));
  }
  return results;
}

}  // namespace lnss::study
