// python/src/module.cpp — the compiled part of the `lnss` Python package (_lnss).
//
// A thin driver over lnss::pipeline, like the CLI: every function here calls the pipeline
// function the matching `lnss` subcommand calls, and returns its record as a dict (the same
// JSON as the subcommand's summary.json) and its large tables as numpy arrays. Nothing of a
// pipeline step is computed here. Long calls run through runInterruptible (interruptible.hpp):
// the GIL is released and Ctrl-C raises KeyboardInterrupt within ~50 ms.
#include <pybind11/numpy.h>
#include <pybind11/operators.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "convert.hpp"
#include "interruptible.hpp"
#include "lnss/time/utc_labels.hpp"
#include "lnss/core/error.hpp"
#include "lnss/orbit/oem.hpp"
#include "lnss/core/units.hpp"
#include "lnss/pipeline/coverage.hpp"
#include "lnss/visibility/records.hpp"
#include "lnss/render/figures.hpp"
#include "lnss/render/font.hpp"
#include "lnss/render/image.hpp"
#include "lnss/render/renderer.hpp"
#include "lnss/render/views.hpp"
#include "lnss/pipeline/navigate.hpp"
#include "lnss/pipeline/pipeline.hpp"
#include "lnss/study/study.hpp"

#ifndef LNSS_VERSION
#define LNSS_VERSION "0.0.0"
#endif

namespace lnss::python {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// ---- exceptions ---------------------------------------------------------------------------

PyObject* g_error = nullptr;
PyObject* g_input_error = nullptr;
PyObject* g_usage_error = nullptr;
PyObject* g_coverage_error = nullptr;
PyObject* g_numerical_error = nullptr;

PyObject* newException(py::module_& m, const char* name, const char* doc, py::tuple bases) {
  const std::string qualified = std::string("lnss.") + name;
  PyObject* e = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases.ptr(), nullptr);
  if (!e) throw py::error_already_set();
  m.add_object(name, py::handle(e));
  return e;
}

// Raises `type` with attributes message (and, for InputError, file, line, field, expected,
// problems) set on the instance.
void raise(PyObject* type, const std::string& message, const lnss::InputError* input = nullptr) {
  py::object exc = py::reinterpret_borrow<py::object>(type)(message);
  exc.attr("message") = message;
  if (input) {
    exc.attr("file") = input->file();
    exc.attr("line") = input->line();
    exc.attr("field") = input->field();
    exc.attr("expected") = input->expected();
    // A combined error (settings validation) lists every problem after its first line.
    py::list problems;
    const std::string& w = message;
    const std::string head = " problems:";
    const auto at = w.find(head);
    if (at != std::string::npos && w.find('\n') != std::string::npos) {
      std::size_t p = w.find('\n');
      while (p != std::string::npos) {
        const std::size_t q = w.find('\n', p + 1);
        std::string line = w.substr(p + 1, q == std::string::npos ? std::string::npos : q - p - 1);
        line.erase(0, line.find_first_not_of(' '));
        problems.append(line);
        p = q;
      }
    } else {
      problems.append(message);
    }
    exc.attr("problems") = problems;
  }
  PyErr_SetObject(type, exc.ptr());
}

void translate(std::exception_ptr p) {
  try {
    if (p) std::rethrow_exception(p);
  } catch (const lnss::InputError& e) {
    raise(g_input_error, e.what(), &e);
  } catch (const lnss::UsageError& e) {
    raise(g_usage_error, e.what());
  } catch (const lnss::CoverageError& e) {
    raise(g_coverage_error, e.what());
  } catch (const lnss::NumericalError& e) {
    raise(g_numerical_error, e.what());
  } catch (const lnss::Error& e) {
    raise(g_error, e.what());
  }
}

// ---- scene --------------------------------------------------------------------------------

//! A loaded scene and its Environment (built once, immutable); the body meshes are built on
//! first use by a call that casts lines of sight (deterministic: the scene's [shapes]).
struct SceneHandle {
  std::unique_ptr<const pipeline::Environment> env;
  mutable std::once_flag bodies_once;
  mutable std::unique_ptr<const pipeline::BodyShapes> bodies;

  const scene::SceneSettings& settings() const { return env->scene(); }
  pipeline::RunSpan span() const { return pipeline::RunSpan::of(settings()); }
  const pipeline::BodyShapes& shapes() const {
    std::call_once(bodies_once, [this] { bodies = std::make_unique<const pipeline::BodyShapes>(pipeline::buildBodyShapes(settings())); });
    return *bodies;
  }
  std::string lnssName(const std::string& name) const { return settings().resolveLnss(name, "satellite").name; }
};
using ScenePtr = std::shared_ptr<SceneHandle>;

ScenePtr loadScene(const fs::path& path, std::optional<double> duration_days, std::optional<double> step_s,
                   const std::vector<fs::path>& data_dirs) {
  return runInterruptible([=] {
    // As the subcommands do: the span options override the scene's before the environment.
    scene::SceneSettings s = scene::loadScene(path, data_dirs);
    if (duration_days) {
      if (!(*duration_days > 0)) throw UsageError("duration_days: expected a span > 0, got " + std::to_string(*duration_days));
      s.scenario.duration = Duration::days(*duration_days);
    }
    if (step_s) {
      if (!(*step_s > 0)) throw UsageError("step_s: expected a step > 0, got " + std::to_string(*step_s));
      s.scenario.step = Duration::seconds(*step_s);
    }
    auto h = std::make_shared<SceneHandle>();
    h->env = std::make_unique<const pipeline::Environment>(s);
    return h;
  });
}

// ---- states -------------------------------------------------------------------------------

std::optional<Body> bodyNamed(std::string name) {
  std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (name == "sun") return Body::Sun;
  if (name == "moon") return Body::Moon;
  if (name == "earth") return Body::Earth;
  return std::nullopt;
}

bool isGnssName(const std::string& n) {
  return n.size() == 3 && (n[0] == 'G' || n[0] == 'g' || n[0] == 'E' || n[0] == 'e') && std::isdigit(static_cast<unsigned char>(n[1])) &&
         std::isdigit(static_cast<unsigned char>(n[2]));
}

// (N, 6) [m, m/s] of a body, a GNSS satellite or an LNSS satellite at `epochs`, in `frame` about
// `center` (lnss ephemeris --frame / --center: pipeline::outputFrameAbout).
py::array_t<double> states(const ScenePtr& scene, const std::string& name, const std::vector<Epoch>& epochs,
                           const std::string& frame, const std::optional<std::string>& center, bool exact) {
  const std::optional<Body> body = bodyNamed(name);
  const bool gnss = isGnssName(name);
  const std::string c = center ? *center : (body || gnss ? "earth" : "moon");
  const std::optional<Body> center_body = bodyNamed(c);
  if (!center_body || *center_body == Body::Sun) throw UsageError("center: expected earth or moon, got '" + c + "'");
  const FrameId f = pipeline::outputFrameAbout(frame, *center_body, "frame");
  std::vector<double> out = runInterruptible([=] {
    const pipeline::Environment& env = *scene->env;
    std::vector<double> v(epochs.size() * 6);
    const auto put = [&](std::size_t i, const PosVel& pv) {
      for (int k = 0; k < 3; ++k) {
        v[6 * i + k] = pv.position_m[k];
        v[6 * i + 3 + k] = pv.velocity_mps[k];
      }
    };
    if (body) {
      for (std::size_t i = 0; i < epochs.size(); ++i)
        put(i, pipeline::bodyStateIn(env.ephemeris(), env.frames(), *body, *center_body, epochs[i], f));
    } else if (gnss || exact) {
      // The state `lnss ephemeris --satellite` prints (an LNSS satellite integrated to each epoch).
      for (std::size_t i = 0; i < epochs.size(); ++i) put(i, pipeline::computeState(env, name, epochs[i], f).pv);
    } else {
      // An LNSS satellite from its trajectory over the scene's span (what every run uses).
      const pipeline::RunSpan span = scene->span();
      const orbit::Trajectory traj = pipeline::propagateOver(env.lnss(scene->lnssName(name)), env.scene(), span);
      for (std::size_t i = 0; i < epochs.size(); ++i)
        put(i, env.frames().convert(StateVector{epochs[i], traj.frame(), traj.state(epochs[i])}, f).pv);
    }
    return v;
  });
  return ownedArray(std::move(out), {static_cast<py::ssize_t>(epochs.size()), 6});
}

// ---- trajectories -------------------------------------------------------------------------

struct TrajectoryHandle {
  std::string name;
  std::string model;  //!< how it was made (the LnssOrbit's model, or the OEM file)
  std::shared_ptr<const orbit::Trajectory> traj;
};

TrajectoryHandle propagate(const ScenePtr& scene, const std::string& satellite, std::optional<double> step_s) {
  return runInterruptible([=] {
    const pipeline::Environment& env = *scene->env;
    const std::string name = scene->lnssName(satellite);
    const pipeline::RunSpan span = scene->span();
    const pipeline::LnssOrbit& o = env.lnss(name);
    auto traj = std::make_shared<const orbit::Trajectory>(step_s ? o.propagate(span.start, span.stop(), Duration::seconds(*step_s))
                                                                  : pipeline::propagateOver(o, env.scene(), span));
    return TrajectoryHandle{name, o.model(), std::move(traj)};
  });
}

std::vector<TrajectoryHandle> readOem(const std::string& path) {
  const orbit::OemFile f = orbit::readOem(path);
  std::vector<TrajectoryHandle> out;
  for (const orbit::OemSegment& s : f.segments)
    out.push_back({s.metadata.object_name, "OEM " + path, std::make_shared<const orbit::Trajectory>(s.trajectory())});
  return out;
}

void writeOem(const TrajectoryHandle& t, const std::string& path, const std::string& time_system, const Epoch& creation,
              const std::optional<std::string>& object_id) {
  std::vector<orbit::OemSegment> segments;
  segments.push_back(orbit::oemSegmentFrom(*t.traj, {t.name, object_id ? *object_id : "LNSS-" + t.name}, timeScaleFromString(time_system)));
  segments.back().metadata.comments.push_back("Propagated by lnss: " + t.model);
  orbit::writeOem(path, orbit::makeOem(std::move(segments), "lnss " LNSS_VERSION " (Python)", creation));
}

py::array_t<double> trajectoryStates(const TrajectoryHandle& t) {
  const auto& nodes = t.traj->nodes();
  std::vector<double> v(nodes.size() * 6);
  for (std::size_t i = 0; i < nodes.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      v[6 * i + k] = nodes[i].pv.position_m[k];
      v[6 * i + 3 + k] = nodes[i].pv.velocity_mps[k];
    }
  return ownedArray(std::move(v), {static_cast<py::ssize_t>(nodes.size()), 6});
}

py::array_t<double> trajectoryTimes(const TrajectoryHandle& t) {
  const auto& nodes = t.traj->nodes();
  std::vector<double> v(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) v[i] = (nodes[i].epoch - nodes.front().epoch).toSeconds();
  return ownedArray(std::move(v));
}

// ---- visibility ---------------------------------------------------------------------------

//! One schedule.csv row; the numbers are visibility::scheduleRow's (quantized as the file's
//! columns, so each equals the value the CSV holds).
using visibility::EpochRecord;
using visibility::IntervalRecord;
using visibility::ScheduleRecord;
struct SeriesRecord {
  double t_s, bias_error_m, drift_error_mps, bias_3sigma_m, drift_3sigma_mps, nees;
  std::int32_t satellites_used;
};


struct ObservationHandle {
  ScenePtr scene;
  std::shared_ptr<const orbit::Trajectory> traj;
  std::shared_ptr<const pipeline::Observation> obs;
  json extra;    //!< what `lnss visibility` adds to obs->toJson(): provenance, propagation time
  json summary;  //!< as `lnss visibility` writes it, without the output stage's times
  bool rows_kept = true;  //!< false for rows="none": there is no schedule to write
  const visibility::Timeline& tl() const { return obs->timeline; }
};

ObservationHandle observe(const ScenePtr& scene, const std::string& satellite, const std::string& engine,
                          double power_offset_db, const std::string& rows) {
  const pipeline::OcclusionEngine e = pipeline::occlusionEngineFromString(engine);
  if (rows != "unblocked" && rows != "trackable" && rows != "none")
    throw UsageError("rows: expected unblocked, trackable or none, got '" + rows + "'");
  return runInterruptible([=] {
    // The steps of `lnss visibility` (cli/visibility_command.cpp), on the scene's environment.
    const pipeline::Environment& env = *scene->env;
    const std::string name = scene->lnssName(satellite);
    const pipeline::RunSpan span = scene->span();
    const auto t_prop = std::chrono::steady_clock::now();
    auto traj = std::make_shared<const orbit::Trajectory>(pipeline::propagateOver(env.lnss(name), env.scene(), span));
    const double propagation_s = secondsSince(t_prop);
    const pipeline::BodyShapes& bodies = scene->shapes();
    const pipeline::SharedGeometry geo = pipeline::prepareGeometry(env, bodies, e, span);
    pipeline::ObserveSettings os;
    os.power_offset_db = power_offset_db;
    os.rows = rows == "trackable" ? visibility::TimelineRows::Trackable
              : rows == "none"    ? visibility::TimelineRows::None
                                  : visibility::TimelineRows::Unblocked;
    auto obs = std::make_shared<const pipeline::Observation>(pipeline::observe(env, geo, name, *traj, span, os));
    json extra = {{"provenance", env.provenance()}, {"stage_times_s", {{"propagation", propagation_s}}}};
    extra["provenance"]["shapes"] = bodies.provenance();
    json summary = obs->toJson();
    summary.update(extra, /*merge_objects=*/true);
    return ObservationHandle{scene, std::move(traj), std::move(obs), std::move(extra), std::move(summary), rows != "none"};
  });
}

py::array scheduleArray(const ObservationHandle& o) {
  const visibility::Timeline& tl = o.tl();
  py::array_t<ScheduleRecord> a = hugeArray<ScheduleRecord>(tl.rows.size());
  {
    py::gil_scoped_release release;
    visibility::fillScheduleRecords(tl, a.mutable_data());
  }
  return a;
}

py::array intervalsArray(const ObservationHandle& o) {
  const visibility::Timeline& tl = o.tl();
  std::vector<IntervalRecord> v = visibility::intervalRecords(tl);
  return ownedArray(std::move(v));
}

py::array timelineArray(const ObservationHandle& o) {
  const visibility::Timeline& tl = o.tl();
  std::vector<EpochRecord> v = visibility::epochRecords(tl);
  return ownedArray(std::move(v));
}

std::vector<std::string> epochUtc(const ObservationHandle& o) {
  const visibility::Timeline& tl = o.tl();
  // The labels schedule.csv and timeline.csv carry (one implementation: time/utc_labels.hpp).
  const UtcGridLabels labels(tl.start, tl.step_s, static_cast<std::size_t>(tl.epochs));
  std::vector<std::string> u(labels.size());
  for (std::size_t i = 0; i < u.size(); ++i) u[i] = std::string(labels[i]);
  return u;
}

// ---- filter -------------------------------------------------------------------------------

struct FilterHandle {
  std::shared_ptr<const pipeline::Estimate> estimate;
  json summary;
};

py::array seriesArray(const FilterHandle& f) {
  const timing::TimeSeries& ts = f.estimate->result.runs.front().series;
  std::vector<SeriesRecord> v(ts.t_s.size());
  for (std::size_t k = 0; k < v.size(); ++k)
    v[k] = {ts.t_s[k], ts.bias_error_m[k], ts.drift_error_mps[k], ts.bias_3sigma_m[k], ts.drift_3sigma_mps[k], ts.nees[k],
            ts.satellites_used[k]};
  return ownedArray(std::move(v));
}

// `source`: a schedule.csv path (pipeline::readPlan, as `lnss filter`) or an Observation
// (pipeline::trackingPlanOf its timeline, as a study case).
FilterHandle runFilter(const py::object& source, const pipeline::FilterOptions& o, double duration_s, std::size_t series_every) {
  const pipeline::EstimateSettings es = pipeline::estimateSettingsOf(o);
  if (series_every < 1) throw UsageError("series_every: expected an integer >= 1");
  if (py::isinstance<ObservationHandle>(source)) {
    const ObservationHandle obs = source.cast<ObservationHandle>();
    return runInterruptible([=] {
      auto e = std::make_shared<const pipeline::Estimate>(pipeline::estimate(pipeline::trackingPlanOf(obs.tl()), pipeline::clockOf(o), es));
      json s = e->toJson();
      s["provenance"] = {{"schedule", "timeline of " + obs.obs->satellite + " (lnss.visibility)"},
                         {"clocks_file", o.clocks_file.empty() ? std::string("built-in (paper Table 2)") : o.clocks_file},
                         {"scene", obs.summary["provenance"]["scene"]}};
      return FilterHandle{std::move(e), std::move(s)};
    });
  }
  const fs::path path = source.cast<fs::path>();
  return runInterruptible([=] {
    const pipeline::PlannedSchedule in = pipeline::readPlan(path, duration_s, es.t_pred_s);
    auto e = std::make_shared<const pipeline::Estimate>(pipeline::estimate(in.plan, pipeline::clockOf(o), es));
    json s = pipeline::filterSummary(*e, in, o, series_every);
    return FilterHandle{std::move(e), std::move(s)};
  });
}

// ---- study, proper time -------------------------------------------------------------------

json runStudy(const ScenePtr& scene, std::optional<fs::path> out, study::StudySettings st) {
  const bool temporary = !out;
  if (temporary) {
    out = fs::temp_directory_path() / ("lnss-python-study-" + std::to_string(::getpid()) + "-" +
                                       std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()));
  }
  st.out = *out;
  return runInterruptible([=] {
    struct Cleanup {  // a temporary folder goes when the study ends, finished or not
      fs::path dir;
      bool on;
      ~Cleanup() {
        std::error_code ec;
        if (on) fs::remove_all(dir, ec);
      }
    } cleanup{st.out, temporary};
    study::StudyRunner runner(scene->settings(), st);
    const std::vector<json> records = runner.runOrbits(runner.orbitNames());
    return runner.finish(records);
  });
}

struct ProperTimeHandle {
  std::shared_ptr<relativity::ProperTimeSeries> series;
  json summary;
};

ProperTimeHandle properTime(const ScenePtr& scene, const std::string& satellite, std::optional<double> step_s, double ltc_l_l) {
  relativity::ProperTimeSettings ps;
  ps.step = step_s ? Duration::seconds(*step_s) : scene->settings().scenario.step;
  ps.ltc_l_l = ltc_l_l;
  ps.validate("ltc_l_l/step_s");
  return runInterruptible([=] {
    const std::string name = scene->lnssName(satellite);
    auto s = std::make_shared<relativity::ProperTimeSeries>(pipeline::properTime(*scene->env, name, scene->span(), ps));
    json summary = pipeline::properTimeSummary(*s);
    summary["orbit_model"] = scene->env->lnss(name).model();  // as writeProperTime records it
    return ProperTimeHandle{s, std::move(summary)};
  });
}

// A series' column as an array that keeps the whole series alive (no copy).
py::array_t<double> seriesColumn(const ProperTimeHandle& p, std::vector<double> relativity::ProperTimeSeries::*column) {
  const std::vector<double>& v = (*p.series).*column;
  auto* keep = new std::shared_ptr<relativity::ProperTimeSeries>(p.series);
  py::capsule owner(keep, [](void* q) { delete static_cast<std::shared_ptr<relativity::ProperTimeSeries>*>(q); });
  return py::array_t<double>({static_cast<py::ssize_t>(v.size())}, v.data(), owner);
}

// `lnss navigate`'s steps (cli/navigate_command.cpp) on the scene's environment; the summary
// is what writeNavigation writes (nav.toJson() with the provenance merged in).
json navigate(const ScenePtr& scene, const std::string& satellite, pipeline::NavigateSettings ns, const std::string& error_model) {
  try {
    ns.nav.measurement.errors = navigation::navigationErrorModel(timing::ErrorModel::named(error_model));
  } catch (const UsageError& u) {
    throw UsageError(std::string("error_model: ") + u.what());
  }
  ns.validate();
  return runInterruptible([=] {
    const pipeline::Environment& env = *scene->env;
    const std::string name = scene->lnssName(satellite);
    const pipeline::RunSpan span = scene->span();
    const pipeline::SharedGeometry geo = pipeline::prepareGeometry(env, scene->shapes(), pipeline::OcclusionEngine::Embree, span);
    const orbit::Trajectory traj = pipeline::propagateOver(env.lnss(name), env.scene(), span);
    pipeline::ObserveSettings os;
    os.rows = visibility::TimelineRows::Trackable;
    const pipeline::Observation obs = pipeline::observe(env, geo, name, traj, span, os);
    json j = pipeline::navigate(env, geo, obs, traj, span, ns).toJson();
    j.update(json{{"provenance", env.provenance()}}, /*merge_objects=*/true);
    return j;
  });
}

// `lnss coverage`'s steps (cli/coverage_command.cpp) on the scene's environment: the summary
// is what writeCoverage writes (c.toJson() with the UERE runs' time, one rank and the
// provenance merged in); the per-site columns are sites.csv's, unrounded.
struct CoverageHandle {
  json summary;
  std::vector<std::string> site;
  std::vector<double> lat_deg, lon_deg;
  std::vector<std::vector<double>> metrics;  //!< per coverage::kSiteMetricNames, per site
};

CoverageHandle coverageOf(const ScenePtr& scene, const std::string& terrain) {
  if (terrain != "sphere" && terrain != "dem") throw UsageError("terrain: expected sphere or dem, got '" + terrain + "'");
  pipeline::checkCoverageScene(scene->settings(), terrain == "dem");
  return runInterruptible([=] {
    const pipeline::Environment& env = *scene->env;
    const pipeline::CoverageRun run = pipeline::runCoverage(env, scene->shapes(), terrain == "dem");
    const pipeline::CoverageResult& c = run.result;
    const double uere_s = run.uere_runs_s;
    CoverageHandle h;
    h.summary = c.toJson();
    h.summary.update(json{{"uere_runs_s", uere_s}, {"ranks", 1}, {"provenance", env.provenance()}}, /*merge_objects=*/true);
    h.metrics.resize(std::size(coverage::kSiteMetricNames));
    for (std::size_t i = 0; i < c.sites.size(); ++i) {
      const coverage::Site& site = c.sites[i];
      h.site.push_back(pipeline::siteLabel(c, i));
      h.lat_deg.push_back(site.lat_rad / units::kDegree);
      h.lon_deg.push_back(site.lon_rad / units::kDegree);
      for (std::size_t k = 0; k < h.metrics.size(); ++k) {
        double v = 0.0;
        coverage::siteMetric(c.metrics[i], coverage::kSiteMetricNames[k], v);
        h.metrics[k].push_back(v);
      }
    }
    return h;
  });
}

// `lnss render`'s steps (cli/render_command.cpp) for one picture, as an (H, W, 4) RGBA array:
// the OSMesa context is made, used and destroyed on the worker thread (contexts are per thread).
py::array renderImage(const ScenePtr& scene, const std::string& utc, int width, int height, const std::string& view,
                      const std::string& satellite, int samples, const std::string& earth_texture, const std::string& moon_texture) {
  const render::View v = render::viewFromString(view);
  const Epoch t0 = Epoch::parse(utc, TimeScale::UTC);
  render::Image img = runInterruptible([=] {
    render::Renderer renderer({width, height, samples});
    const render::Font font(render::findFont());
    const scene::LnssSatellite& sat = render::viewSatellite(scene->settings(), v, satellite);
    render::ViewSettings vs;
    vs.width_px = width;
    vs.height_px = height;
    vs.earth_texture = earth_texture;
    vs.moon_texture = moon_texture;
    render::SceneViews views(*scene->env, scene->shapes(), vs);
    views.prepare(v, sat, t0, t0);
    return render::renderFigure(renderer, font, views.figure(t0));
  });
  const py::ssize_t h = img.height, w = img.width;
  return ownedArray(std::move(img.rgba), {h, w, 4});
}

Epoch toEpoch(const py::handle& h, TimeScale scale) {
  if (py::isinstance<Epoch>(h)) return h.cast<Epoch>();
  return Epoch::parse(h.cast<std::string>(), scale);
}

}  // namespace
}  // namespace lnss::python

using namespace lnss;
using namespace lnss::python;

PYBIND11_MODULE(_lnss, m) {
  m.doc() = "lnss compiled core: the lnss C++ pipeline (import lnss, not this module).";
  m.attr("__version__") = LNSS_VERSION;

  // Exceptions: lnss.Error and its kinds, as the C++ types (core/error.hpp).
  g_error = newException(m, "Error", "Base of every lnss error (C++ lnss::Error).", py::make_tuple(py::handle(PyExc_RuntimeError)));
  g_input_error = newException(
      m, "InputError",
      "Bad input (C++ lnss::InputError): a scene, almanac, OEM, schedule... Attributes: file, line (0 = the whole "
      "file), field, expected, message, problems (every problem of a combined validation error).",
      py::make_tuple(py::handle(g_error), py::handle(PyExc_ValueError)));
  g_usage_error = newException(m, "UsageError", "A bad argument value (C++ lnss::UsageError; exit code 2 in the CLI).",
                               py::make_tuple(py::handle(g_error), py::handle(PyExc_ValueError)));
  g_coverage_error = newException(m, "CoverageError", "An epoch outside a data set's span (C++ lnss::CoverageError).",
                                  py::make_tuple(py::handle(g_error), py::handle(PyExc_ValueError)));
  g_numerical_error = newException(m, "NumericalError", "A computation that failed to converge (C++ lnss::NumericalError).",
                                   py::make_tuple(py::handle(g_error), py::handle(PyExc_ArithmeticError)));
  for (const char* a : {"file", "field", "expected"}) PyObject_SetAttrString(g_input_error, a, py::str("").ptr());
  PyObject_SetAttrString(g_input_error, "line", py::int_(0).ptr());
  py::register_exception_translator(&translate);

  PYBIND11_NUMPY_DTYPE(ScheduleRecord, t_s, epoch, prn, block, system, visible, cn0_dbhz, range_m, range_rate_mps,
                       off_boresight_deg, tx_azimuth_deg, rx_off_boresight_deg, tx_gain_dbi, rx_gain_dbi);
  PYBIND11_NUMPY_DTYPE(IntervalRecord, prn, block, system, start_t_s, stop_t_s, duration_s);
  PYBIND11_NUMPY_DTYPE(EpochRecord, t_s, visible_count, unblocked_count, empty_cause);
  PYBIND11_NUMPY_DTYPE(SeriesRecord, t_s, bias_error_m, drift_error_mps, bias_3sigma_m, drift_3sigma_mps, nees, satellites_used);

  // ---- Epoch
  py::class_<Epoch>(m, "Epoch",
                    "One instant (C++ lnss::Epoch: whole seconds since J2000 TAI plus a fraction), independent of any "
                    "time scale. Scales are named by strings: 'UTC', 'TAI', 'TT', 'GPST' (or 'GPS'), 'TDB'.")
      .def(py::init([](const std::string& text, const std::string& scale) { return Epoch::parse(text, timeScaleFromString(scale)); }),
           py::arg("text"), py::arg("scale") = "UTC",
           "Parses ISO 8601 ('2025-11-09T00:00:00', day-of-year '2025-313T00:00:00', optional trailing ' TDB' or 'Z'); "
           "without a suffix the text is in `scale`. Raises InputError naming the bad field.")
      .def_static("parse", [](const std::string& text, const std::string& scale) { return Epoch::parse(text, timeScaleFromString(scale)); },
                  py::arg("text"), py::arg("scale") = "UTC", "Same as Epoch(text, scale).")
      .def_static("from_jd2", [](double jd1, double jd2, const std::string& scale) { return Epoch::fromJd2(jd1, jd2, timeScaleFromString(scale)); },
                  py::arg("jd1"), py::arg("jd2"), py::arg("scale"), "From a two-part Julian Date (days) in `scale`.")
      .def_static("from_seconds_since_j2000",
                  [](std::int64_t whole_s, double fraction_s, const std::string& scale) {
                    return Epoch::fromSecondsSinceJ2000(whole_s, fraction_s, timeScaleFromString(scale));
                  },
                  py::arg("whole_s"), py::arg("fraction_s"), py::arg("scale"),
                  "From seconds since J2000.0 (2000-01-01T12:00:00) counted in `scale` (not UTC).")
      .def("iso", [](const Epoch& e, const std::string& scale, int decimals) { return e.toIso8601(timeScaleFromString(scale), decimals); },
           py::arg("scale") = "UTC", py::arg("decimals") = 3,
           "ISO 8601 'YYYY-MM-DDThh:mm:ss.fff' in `scale` with `decimals` digits of seconds (no suffix).")
      .def("to_jd2", [](const Epoch& e, const std::string& scale) {
             const Jd2 j = e.toJd2(timeScaleFromString(scale));
             return py::make_tuple(j.jd1, j.jd2);
           }, py::arg("scale"), "Two-part Julian Date (jd1, jd2) [days] in `scale`.")
      .def("seconds_since_j2000", [](const Epoch& e, const std::string& scale) { return e.secondsSinceJ2000(timeScaleFromString(scale)); },
           py::arg("scale"), "Seconds since J2000.0 counted in `scale`, as one float (~1e-7 s resolution).")
      .def("calendar", [](const Epoch& e, const std::string& scale) {
             const CalendarDate c = e.toCalendar(timeScaleFromString(scale));
             return py::make_tuple(c.year, c.month, c.day, c.hour, c.minute, c.second);
           }, py::arg("scale") = "UTC", "(year, month, day, hour, minute, second) in `scale`.")
      .def_property_readonly("tai_minus_utc_s", &Epoch::taiMinusUtc_s, "TAI - UTC at this instant [s] (leap seconds).")
      .def("add_seconds", [](const Epoch& e, double dt_s) { return e + Duration::seconds(dt_s); }, py::arg("dt_s"),
           "This epoch plus dt_s [s] (a new Epoch).")
      .def("__sub__", [](const Epoch& a, const Epoch& b) { return (a - b).toSeconds(); }, "a - b in seconds [s].")
      .def(py::self == py::self)
      .def(py::self != py::self)
      .def(py::self < py::self)
      .def(py::self <= py::self)
      .def(py::self > py::self)
      .def(py::self >= py::self)
      .def("__hash__", [](const Epoch& e) { return py::hash(py::make_tuple(e.toIso8601(TimeScale::TAI, 12))); })
      .def("__str__", [](const Epoch& e) { return e.toIso8601(TimeScale::UTC, 3) + " UTC"; })
      .def("__repr__", [](const Epoch& e) { return "lnss.Epoch('" + e.toIso8601(TimeScale::UTC, 6) + " UTC')"; });

  // ---- Scene
  py::class_<SceneHandle, ScenePtr>(m, "Scene",
                                    "A loaded scene and its environment (ephemeris, frames, constellation, gravity, link "
                                    "budget, LNSS orbits), built once and immutable (lnss.load_scene).")
      .def_property_readonly("file", [](const SceneHandle& s) { return s.settings().file.string(); }, "The scene file.")
      .def_property_readonly("name", [](const SceneHandle& s) { return s.settings().scenario.name; }, "[scenario] name.")
      .def_property_readonly("lnss_names", [](const SceneHandle& s) {
             std::vector<std::string> n;
             for (const auto& o : s.settings().lnss) n.push_back(o.name);
             return n;
           }, "The LNSS satellites, in scene order.")
      .def_property_readonly("gnss_names", [](const SceneHandle& s) {
             std::vector<std::string> n;
             for (const auto& g : s.env->gps()) n.push_back(g.id());
             for (const auto& g : s.env->galileo()) n.push_back(g.id());
             return n;
           }, "The GNSS transmitters: G01..G32, then E01..E36 with Galileo.")
      .def_property_readonly("start", [](const SceneHandle& s) { return s.settings().scenario.start; }, "Start of the span (Epoch).")
      .def_property_readonly("duration_s", [](const SceneHandle& s) { return s.settings().scenario.duration.toSeconds(); },
                             "Span [s] (after any duration_days override).")
      .def_property_readonly("step_s", [](const SceneHandle& s) { return s.settings().scenario.step.toSeconds(); }, "Grid step [s].")
      .def_property_readonly("provenance", [](const SceneHandle& s) { return toPython(s.env->provenance()); },
                             "Files (with SHA-256), models and settings of the environment, as every output records them.")
      .def("__repr__", [](const SceneHandle& s) {
        return "lnss.Scene('" + s.settings().file.string() + "', " + std::to_string(s.settings().lnss.size()) + " LNSS, " +
               std::to_string(s.settings().scenario.duration.toSeconds()) + " s)";
      });

  m.def("_load_scene", &loadScene, py::arg("path"), py::arg("duration_days") = py::none(), py::arg("step_s") = py::none(),
        py::arg("data_dirs") = std::vector<fs::path>{});
  m.def("_states",
        [](const ScenePtr& s, const std::string& name, const py::iterable& times, const std::string& frame,
           const std::optional<std::string>& center, bool exact) {
          std::vector<Epoch> epochs;
          for (const py::handle h : times) epochs.push_back(toEpoch(h, TimeScale::UTC));
          return states(s, name, epochs, frame, center, exact);
        },
        py::arg("scene"), py::arg("name"), py::arg("epochs"), py::arg("frame"), py::arg("center"), py::arg("exact"));

  // ---- Trajectory
  py::class_<TrajectoryHandle>(m, "Trajectory",
                               "A satellite's sampled states (C++ orbit::Trajectory), interpolated in time (cubic Hermite "
                               "unless the OEM says otherwise). Positions [m], velocities [m/s] in `frame`.")
      .def_readonly("name", &TrajectoryHandle::name, "Satellite (OBJECT_NAME in an OEM).")
      .def_readonly("model", &TrajectoryHandle::model, "How it was made (the orbit model, or the OEM file).")
      .def_property_readonly("frame", [](const TrajectoryHandle& t) { return std::string(toString(t.traj->frame())); },
                             "Frame name (MoonInertial: Moon-centred, ICRF axes).")
      .def_property_readonly("start", [](const TrajectoryHandle& t) { return t.traj->span().first; }, "First node (Epoch).")
      .def_property_readonly("stop", [](const TrajectoryHandle& t) { return t.traj->span().second; }, "Last node (Epoch).")
      .def_property_readonly("t_s", &trajectoryTimes, "(N,) node times [s] since `start`.")
      .def_property_readonly("epochs", [](const TrajectoryHandle& t) {
             std::vector<Epoch> e;
             for (const auto& n : t.traj->nodes()) e.push_back(n.epoch);
             return e;
           }, "The N node epochs (list of Epoch).")
      .def_property_readonly("states", &trajectoryStates, "(N, 6) node states [m, m, m, m/s, m/s, m/s].")
      .def("state", [](const TrajectoryHandle& t, const py::object& at) {
             const PosVel pv = t.traj->state(toEpoch(at, TimeScale::UTC));
             std::vector<double> v{pv.position_m.x(), pv.position_m.y(), pv.position_m.z(),
                                   pv.velocity_mps.x(), pv.velocity_mps.y(), pv.velocity_mps.z()};
             return ownedArray(std::move(v));
           }, py::arg("epoch"), "The interpolated (6,) state at an Epoch (or ISO UTC text); CoverageError outside the span.")
      .def("__len__", [](const TrajectoryHandle& t) { return t.traj->size(); })
      .def("__repr__", [](const TrajectoryHandle& t) {
        return "lnss.Trajectory('" + t.name + "', " + std::to_string(t.traj->size()) + " nodes, " + std::string(toString(t.traj->frame())) + ")";
      });
  m.def("_propagate", &propagate, py::arg("scene"), py::arg("satellite"), py::arg("step_s") = py::none());
  m.def("_read_oem", &readOem, py::arg("path"));
  m.def("_write_oem", &writeOem, py::arg("trajectory"), py::arg("path"), py::arg("time_system"), py::arg("creation"),
        py::arg("object_id") = py::none());
  m.def("_write_orbits",
        [](const ScenePtr& s, const std::vector<std::string>& names, const std::string& path, std::optional<double> step_s,
           const std::string& time_system, const Epoch& creation) {
          std::vector<std::string> exact;
          for (const std::string& n : names) exact.push_back(s->lnssName(n));
          if (exact.empty())
            for (const auto& o : s->settings().lnss) exact.push_back(o.name);
          const Duration step = step_s ? Duration::seconds(*step_s) : s->settings().propagation.output_step;
          const TimeScale ts = timeScaleFromString(time_system);
          return toPython(runInterruptible([=] { return pipeline::writeOrbits(*s->env, exact, s->span(), step, ts, path, creation); }));
        },
        py::arg("scene"), py::arg("names"), py::arg("path"), py::arg("step_s"), py::arg("time_system"), py::arg("creation"));

  // ---- Observation
  py::class_<ObservationHandle>(m, "Observation",
                                "One LNSS orbit's visibility timeline (pipeline::observe), as `lnss visibility` computes it.")
      .def_property_readonly("summary", [](const ObservationHandle& o) { return toPython(o.summary); },
                             "The visibility summary: the JSON of `lnss visibility`'s summary.json (stage_times_s without "
                             "the output stage).")
      .def_property_readonly("satellite", [](const ObservationHandle& o) { return o.obs->satellite; }, "The LNSS satellite.")
      .def_property_readonly("start", [](const ObservationHandle& o) { return o.tl().start; }, "t_s = 0 (Epoch).")
      .def_property_readonly("step_s", [](const ObservationHandle& o) { return o.tl().step_s; }, "Grid step [s].")
      .def_property_readonly("duration_s", [](const ObservationHandle& o) { return o.tl().duration_s; }, "Span [s].")
      .def_property_readonly("trajectory", [](const ObservationHandle& o) {
             return TrajectoryHandle{o.obs->satellite, o.obs->orbit_model, o.traj};
           }, "The LNSS trajectory the timeline was computed on (MoonInertial).")
      .def("_schedule", &scheduleArray)
      .def("_intervals", &intervalsArray)
      .def("_timeline", &timelineArray)
      .def("epoch_utc", &epochUtc, "UTC text of every grid epoch, as schedule.csv writes it ('...T00:00:00.000Z').")
      .def("write",
           [](const ObservationHandle& o, const fs::path& dir, bool schedule) {
             if (schedule && !o.rows_kept)
               throw UsageError("write: this observation keeps no lines (rows='none'); write(dir, schedule=False)");
             const auto obs = o.obs;
             const json extra = o.extra;
             return toPython(runInterruptible([=] { return pipeline::writeObservation(*obs, dir, schedule, extra); }));
           },
           py::arg("dir"), py::arg("schedule") = true,
           "Writes DIR/summary.json, intervals.csv, timeline.csv and (schedule) schedule.csv, as `lnss visibility` "
           "does; returns the summary written.");
  m.def("_visibility", &observe, py::arg("scene"), py::arg("satellite"), py::arg("engine"), py::arg("power_offset_db"),
        py::arg("rows"));

  // ---- filter
  py::class_<FilterHandle>(m, "FilterResult", "A timing-filter run (pipeline::estimate): its record and its first run's series.")
      .def_property_readonly("summary", [](const FilterHandle& f) { return toPython(f.summary); },
                             "The record: the JSON of `lnss filter`'s summary.json (rms_bias_us, rms_drift_ns_per_s, "
                             "lunar_uere_m, ...).")
      .def("_series", &seriesArray)
      .def("timeseries_csv", [](const FilterHandle& f, std::size_t every) { return f.estimate->timeseriesCsv(every); },
           py::arg("every") = 1, "The first run's series as `lnss filter`'s timeseries.csv text.");
  {
    const timing::MeasurementSettings d{};
    m.def("_filter",
          [](const py::object& source, const std::string& clock, int m_, std::uint64_t seed, int runs, const std::string& true_clock,
             const std::string& error_model, const std::string& handling, int clock_states, double step_s,
             const std::string& clocks_file, double eph_sigma_m, double sis_sigma_m, double dll_bandwidth_hz,
             double dll_spacing_chips, double fll_bandwidth_hz, bool range_rate, bool eph_common, double duration_s,
             std::size_t series_every) {
            pipeline::FilterOptions o;
            o.clock = clock;
            o.clocks_file = clocks_file;
            o.m = m_;
            o.seed = seed;
            o.runs = runs;
            o.true_clock = true_clock;
            o.error_model = error_model;
            o.correlated_handling = handling;
            o.clock_states = clock_states;
            o.step_s = step_s;
            o.measurement.eph_sigma_m = eph_sigma_m;
            o.measurement.sis_range_sigma_m = sis_sigma_m;
            o.measurement.dll_bandwidth_hz = dll_bandwidth_hz;
            o.measurement.dll_spacing_chips = dll_spacing_chips;
            o.measurement.fll_bandwidth_hz = fll_bandwidth_hz;
            o.measurement.use_range_rate = range_rate;
            o.measurement.eph_common_to_all_satellites = eph_common;
            return runFilter(source, o, duration_s, series_every);
          },
          py::arg("source"), py::arg("clock"), py::arg("m"), py::arg("seed") = 1, py::arg("runs") = 1,
          py::arg("true_clock") = "paper", py::arg("error_model") = "", py::arg("correlated_handling") = "consider",
          py::arg("clock_states") = 2, py::arg("step_s") = 0.0, py::arg("clocks_file") = "",
          py::arg("eph_sigma_m") = d.eph_sigma_m, py::arg("sis_sigma_m") = d.sis_range_sigma_m,
          py::arg("dll_bandwidth_hz") = d.dll_bandwidth_hz, py::arg("dll_spacing_chips") = d.dll_spacing_chips,
          py::arg("fll_bandwidth_hz") = d.fll_bandwidth_hz, py::arg("range_rate") = d.use_range_rate,
          py::arg("eph_common") = d.eph_common_to_all_satellites, py::arg("duration_s") = 0.0, py::arg("series_every") = 1);
  }

  // ---- study, proper time
  {
    const study::StudySettings d{};
    m.def("_study",
          [](const ScenePtr& s, std::optional<fs::path> out, const std::vector<std::string>& orbits,
             const std::vector<std::string>& clocks, const std::vector<int>& m_, int seeds, std::uint64_t seed,
             const std::string& truth, int jobs, const std::string& error_model, bool reconcile, bool navigate, bool plots,
             bool schedules, bool resume) {
            study::StudySettings st;
            st.orbits = orbits;
            st.clocks = clocks;
            if (!m_.empty()) st.m = m_;
            st.seeds = seeds;
            st.seed = seed;
            if (truth != "paper" && truth != "stochastic") throw UsageError("truth: expected paper or stochastic, got '" + truth + "'");
            st.truth = truth == "stochastic" ? timing::TruthModel::Stochastic : timing::TruthModel::Paper;
            st.jobs = jobs;
            st.error_model = error_model;
            st.reconcile = reconcile;
            st.navigate = navigate;
            st.plots = plots;
            st.write_schedules = schedules;
            st.resume = resume;
            return toPython(runStudy(s, out, st));
          },
          py::arg("scene"), py::arg("out"), py::arg("orbits"), py::arg("clocks"), py::arg("m"), py::arg("seeds") = d.seeds,
          py::arg("seed") = d.seed, py::arg("truth") = "paper", py::arg("jobs") = d.jobs, py::arg("error_model") = d.error_model,
          py::arg("reconcile") = d.reconcile, py::arg("navigate") = d.navigate, py::arg("plots") = false,
          py::arg("schedules") = d.write_schedules, py::arg("resume") = d.resume);
  }

  py::class_<ProperTimeHandle>(m, "ProperTime",
                               "The proper time of an LNSS clock against TT and LTC (pipeline::properTime), on the scene's grid.")
      .def_property_readonly("summary", [](const ProperTimeHandle& p) { return toPython(p.summary); },
                             "rate_vs_tt_us_per_day, periodic_pp_us, ...: `lnss proper-time`'s summary.json "
                             "satellites.<NAME>.")
      .def_property_readonly("t_s", [](const ProperTimeHandle& p) { return seriesColumn(p, &relativity::ProperTimeSeries::t_s); },
                             "(N,) [s] since the start.")
      .def_property_readonly("tau_minus_tt_s", [](const ProperTimeHandle& p) {
             return seriesColumn(p, &relativity::ProperTimeSeries::tau_minus_tt_s);
           }, "(N,) tau - TT [s], 0 at the start.")
      .def_property_readonly("tau_minus_tt_periodic_s", [](const ProperTimeHandle& p) {
             return seriesColumn(p, &relativity::ProperTimeSeries::tau_minus_tt_periodic_s);
           }, "(N,) tau - TT less its least-squares line [s].")
      .def_property_readonly("tau_minus_ltc_s", [](const ProperTimeHandle& p) {
             return seriesColumn(p, &relativity::ProperTimeSeries::tau_minus_ltc_s);
           }, "(N,) tau - LTC [s], 0 at the start.")
      .def_property_readonly("tau_minus_ltc_periodic_s", [](const ProperTimeHandle& p) {
             return seriesColumn(p, &relativity::ProperTimeSeries::tau_minus_ltc_periodic_s);
           }, "(N,) tau - LTC less its least-squares line [s].");
  m.def("_proper_time", &properTime, py::arg("scene"), py::arg("satellite"), py::arg("step_s") = py::none(),
        py::arg("ltc_l_l") = timescales::kDefaultLtcLL);

  {
    const pipeline::NavigateSettings d{};
    m.def("_navigate",
          [](const ScenePtr& s, const std::string& satellite, const std::string& clock, int m_, int runs, std::uint64_t seed,
             int gravity_degree, std::optional<double> q_accel_m2ps3, const std::string& truth, const std::string& error_model,
             double settle_s) {
            pipeline::NavigateSettings ns;
            ns.runs = runs;
            ns.seed = seed;
            ns.gravity_degree = gravity_degree;
            ns.q_accel_m2ps3 = q_accel_m2ps3;
            ns.nav.clock = timing::builtinClock(clock);
            ns.nav.m = m_;
            if (truth != "paper" && truth != "stochastic") throw UsageError("truth: expected paper or stochastic, got '" + truth + "'");
            ns.nav.truth = truth == "paper" ? timing::TruthModel::Paper : timing::TruthModel::Stochastic;
            ns.nav.settle_s = settle_s;
            return toPython(navigate(s, satellite, ns, error_model));
          },
          py::arg("scene"), py::arg("satellite") = "LNSS", py::arg("clock") = "CSAC", py::arg("m") = d.nav.m,
          py::arg("runs") = d.runs, py::arg("seed") = d.seed, py::arg("gravity_degree") = d.gravity_degree,
          py::arg("q_accel_m2ps3") = py::none(), py::arg("truth") = "stochastic", py::arg("error_model") = "gps",
          py::arg("settle_s") = d.nav.settle_s);
  }

  m.def("_coverage",
        [](const ScenePtr& scene, const std::string& terrain) {
          const CoverageHandle h = coverageOf(scene, terrain);
          py::dict columns;
          columns["site"] = py::cast(h.site);
          columns["lat_deg"] = py::array_t<double>(static_cast<py::ssize_t>(h.lat_deg.size()), h.lat_deg.data());
          columns["lon_deg"] = py::array_t<double>(static_cast<py::ssize_t>(h.lon_deg.size()), h.lon_deg.data());
          for (std::size_t k = 0; k < h.metrics.size(); ++k)
            columns[coverage::kSiteMetricNames[k]] = py::array_t<double>(static_cast<py::ssize_t>(h.metrics[k].size()), h.metrics[k].data());
          return py::make_tuple(toPython(h.summary), columns);
        },
        py::arg("scene"), py::arg("terrain") = "sphere");

  m.def("_render", &renderImage, py::arg("scene"), py::arg("utc"), py::arg("width") = 1280, py::arg("height") = 720,
        py::arg("view") = "snapshot", py::arg("satellite") = "", py::arg("samples") = 4,
        py::arg("earth_texture") = render::kDefaultEarthTexture, py::arg("moon_texture") = render::kDefaultMoonTexture);

  m.def("_abandoned_workers", &abandonedCount, "Interrupted calls whose worker thread has not been joined yet.");
  m.def("_join_abandoned", &joinAbandoned, "Waits for the worker threads of interrupted calls (run at exit).");
}
