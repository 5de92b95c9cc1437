// `lnss export`: the CZML's content against the pipeline that made it, its shape against the
// CZML schema (scripts/check_czml.py), its refusals, and the offline viewer in headless
// Chromium (a screenshot with the Moon, an orbit and lines of sight).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "lnss/czml/czml.hpp"
#include "lnss/pipeline/pipeline.hpp"
#include "lnss/render/image.hpp"
#include "lnss/scene/scene.hpp"
#include "run_cli.hpp"

namespace fs = std::filesystem;
using lnss_test::run;
using nlohmann::json;

namespace {

const std::string kElfo = std::string(LNSS_SOURCE_DIR) + "/scenes/elfo.toml";
constexpr double kDurationDays = 0.1;  // 145 epochs at 60 s: a second of work

// Per-process folders (ctest runs the tests of this file in parallel processes), removed at
// exit unless LNSS_KEEP_TEST_OUTPUT is set.
std::vector<fs::path>& created() {
  static std::vector<fs::path> v;
  return v;
}
struct RemoveOutputs : ::testing::Environment {
  void TearDown() override {
    if (std::getenv("LNSS_KEEP_TEST_OUTPUT")) return;
    std::error_code ec;
    for (const fs::path& p : created()) fs::remove_all(p, ec);
  }
};
[[maybe_unused]] ::testing::Environment* const kRemoveOutputs = ::testing::AddGlobalTestEnvironment(new RemoveOutputs);

fs::path fresh(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("lnss_export_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  created().push_back(d);
  return d;
}

json readCzml(const fs::path& dir) { return json::parse(lnss_test::slurp((dir / "scene.czml").string())); }

std::map<std::string, json> byId(const json& doc) {
  std::map<std::string, json> m;
  for (const json& p : doc) m[p["id"].get<std::string>()] = p;
  return m;
}

lnss::Epoch parseIso(const std::string& s) { return lnss::Epoch::parse(s, lnss::TimeScale::UTC); }

// The pipeline run the export should have made: same scene, span and grid.
struct Reference {
  lnss::scene::SceneSettings scene;
  std::unique_ptr<lnss::pipeline::Environment> env;
  lnss::pipeline::RunSpan span;
  std::unique_ptr<lnss::orbit::Trajectory> traj;
  std::unique_ptr<lnss::pipeline::Observation> obs;
};
const Reference& reference() {
  static const Reference* r = [] {
    auto* x = new Reference;
    x->scene = lnss::scene::loadScene(kElfo);
    x->scene.scenario.duration = lnss::Duration::days(kDurationDays);
    x->env = std::make_unique<lnss::pipeline::Environment>(x->scene);
    x->span = lnss::pipeline::RunSpan::of(x->scene);
    const auto bodies = lnss::pipeline::buildBodyShapes(x->scene);
    const auto geo = lnss::pipeline::prepareGeometry(*x->env, bodies, lnss::pipeline::OcclusionEngine::Embree, x->span);
    x->traj = std::make_unique<lnss::orbit::Trajectory>(lnss::pipeline::propagateOver(x->env->lnss("ELFO"), x->scene, x->span));
    x->obs = std::make_unique<lnss::pipeline::Observation>(lnss::pipeline::observe(*x->env, geo, "ELFO", *x->traj, x->span));
    return x;
  }();
  return *r;
}

const fs::path& exported() {
  static const fs::path dir = [] {
    const fs::path d = fresh("elfo");
    const auto r = run("export --scene " + kElfo + " --duration-days " + std::to_string(kDurationDays) + " --out " + d.string());
    EXPECT_EQ(r.code, 0) << r.out;
    return d;
  }();
  return dir;
}

// Every [t, x, y, z] sample of a packet's position: (epoch, position [m]).
std::vector<std::pair<lnss::Epoch, Eigen::Vector3d>> samples(const json& position) {
  const lnss::Epoch epoch = parseIso(position["epoch"].get<std::string>());
  const json& c = position["cartesian"];
  std::vector<std::pair<lnss::Epoch, Eigen::Vector3d>> out;
  for (std::size_t i = 0; i + 3 < c.size(); i += 4)
    out.push_back({epoch + lnss::Duration::seconds(c[i].get<double>()),
                   {c[i + 1].get<double>(), c[i + 2].get<double>(), c[i + 3].get<double>()}});
  return out;
}

}  // namespace

TEST(ExportCli, DocumentPacketAndEntityIds) {
  const json doc = readCzml(exported());
  ASSERT_TRUE(doc.is_array());
  EXPECT_EQ(doc[0]["id"], "document");
  EXPECT_EQ(doc[0]["version"], "1.0");
  EXPECT_EQ(doc[0]["clock"]["currentTime"], "2025-11-09T00:00:00.000000Z");
  EXPECT_EQ(doc[0]["clock"]["interval"], "2025-11-09T00:00:00.000000Z/2025-11-09T02:24:00.000000Z");  // 0.1 d
  const auto ids = byId(doc);
  std::set<std::string> expected = {"document", "Moon", "Earth", "ELFO"};
  for (const auto& s : reference().env->gps()) {
    expected.insert(s.id());
    expected.insert("los-" + s.id() + "-ELFO");
  }
  std::set<std::string> got;
  for (const auto& [id, p] : ids) got.insert(id);
  EXPECT_EQ(got, expected);
  EXPECT_EQ(ids.at("ELFO")["position"]["referenceFrame"], "FIXED");
  EXPECT_EQ(ids.at("ELFO")["position"]["interpolationAlgorithm"], "LAGRANGE");
  EXPECT_TRUE(ids.at("ELFO").contains("path"));
  EXPECT_EQ(ids.at("los-G05-ELFO")["polyline"]["positions"]["references"], json({"G05#position", "ELFO#position"}));
}

// Oracle: the pipeline's own states at each sample epoch. LNSS: the trajectory of
// propagateOver turned into MoonME by the frame service; GNSS: computeState (what
// `lnss ephemeris --satellite G05 --frame MoonME --center moon` prints); Earth: bodyStateIn.
// The CZML's numbers are shortest round-trip decimals of the same doubles; 1e-6 m allows
// the last-bit difference of a differently composed transform.
TEST(ExportCli, SamplesEqualThePipelineStates) {
  const Reference& ref = reference();
  const auto ids = byId(readCzml(exported()));
  const auto& frames = ref.env->frames();
  const auto lnss_samples = samples(ids.at("ELFO")["position"]);
  ASSERT_EQ(lnss_samples.size(), static_cast<std::size_t>(ref.obs->timeline.epochs));
  double worst_m = 0.0;
  for (const auto& [t, r_m] : lnss_samples) {
    const auto me = frames.convert(lnss::StateVector{t, lnss::FrameId::MoonInertial, ref.traj->state(t)}, lnss::FrameId::MoonME);
    worst_m = std::max(worst_m, (me.pv.position_m - r_m).norm());
  }
  EXPECT_LT(worst_m, 1e-6);
  for (const auto& s : ref.env->gps()) {
    for (const auto& [t, r_m] : samples(ids.at(s.id())["position"]))
      ASSERT_LT((lnss::pipeline::computeState(*ref.env, s.id(), t, lnss::FrameId::MoonME).pv.position_m - r_m).norm(), 1e-6)
          << s.id() << " at " << t.toIso8601(lnss::TimeScale::UTC);
  }
  for (const auto& [t, r_m] : samples(ids.at("Earth")["position"])) {
    const auto e = lnss::pipeline::bodyStateIn(ref.env->ephemeris(), frames, lnss::Body::Earth, lnss::Body::Moon, t,
                                               lnss::FrameId::MoonME);
    ASSERT_LT((e.position_m - r_m).norm(), 1e-6) << t.toIso8601(lnss::TimeScale::UTC);
  }
}

// A caller's geometry and trajectories (a study's, over a longer span) replace the export's own:
// oracle 1, the CLI's export over the same 0.1 d, which builds and propagates its own (the
// tables' nodes and the propagation's steps start at the same epoch, so the documents are
// equal but for micrometres in the ELFO's samples); oracle 2, a trajectory given under the satellite's name is the one drawn.
TEST(ExportCli, GivenGeometryAndTrajectoriesAreTheOnesUsed) {
  const Reference& ref = reference();
  lnss::scene::SceneSettings longer = ref.scene;
  longer.scenario.duration = lnss::Duration::days(2 * kDurationDays);
  const lnss::pipeline::RunSpan long_span = lnss::pipeline::RunSpan::of(longer);
  const auto bodies = lnss::pipeline::buildBodyShapes(ref.scene);
  const auto geo = lnss::pipeline::prepareGeometry(*ref.env, bodies, lnss::pipeline::OcclusionEngine::Embree, long_span);
  std::map<std::string, lnss::orbit::Trajectory> trajectories;
  trajectories.emplace("ELFO", lnss::pipeline::propagateOver(ref.env->lnss("ELFO"), longer, long_span));
  lnss::czml::ExportSettings es;
  es.geometry = &geo;
  es.trajectories = &trajectories;
  const lnss::czml::Export e = lnss::czml::exportScene(*ref.env, bodies, ref.span, es);
  // Equal packet by packet, but for the ELFO's samples: a propagation that ends at 0.1 d takes a
  // shorter last step than one going on to 0.2 d, which moves the samples by micrometres
  // (measured 7e-6 m); 1e-4 m bounds that and is 1e-5 of a pixel at any zoom the viewer allows.
  json given = e.document, own = readCzml(exported());
  ASSERT_EQ(given.size(), own.size());
  for (std::size_t i = 0; i < given.size(); ++i) {
    if (given[i]["id"] == "ELFO") {
      json& a = given[i]["position"]["cartesian"];
      const json& b = own[i]["position"]["cartesian"];
      ASSERT_EQ(a.size(), b.size());
      for (std::size_t j = 0; j < a.size(); ++j) EXPECT_NEAR(a[j].get<double>(), b[j].get<double>(), 1e-4) << j;
      a = b;
    }
    EXPECT_TRUE(given[i] == own[i]) << "packet " << own[i]["id"];
  }

  // The ELFO's packet drawn from another orbit given under its name: a circular 2 000 km one
  // (within 20 km: the lunar field's perturbations over 0.1 d).
  lnss::scene::SceneSettings other = longer;
  auto& kepler = std::get<lnss::scene::KeplerianOrbit>(other.lnss.front().orbit);
  kepler.semi_major_axis_m = 2.0e6;
  kepler.eccentricity = 0.0;
  lnss::pipeline::Environment other_env(other);
  trajectories.insert_or_assign("ELFO", lnss::pipeline::propagateOver(other_env.lnss("ELFO"), other, long_span));
  const auto ids = byId(lnss::czml::exportScene(*ref.env, bodies, ref.span, es).document);
  for (const auto& [t, r_m] : samples(ids.at("ELFO")["position"]))
    ASSERT_NEAR(r_m.norm(), 2.0e6, 2e4) << t.toIso8601(lnss::TimeScale::UTC);
}

// Oracle: the observation's rows (the unblocked lines per grid epoch), turned into intervals
// here by the rule czml.hpp states: epoch i stands for [t_i - h/2, t_i + h/2] clipped to the
// span; consecutive unblocked epochs join. Times are written to the microsecond.
TEST(ExportCli, LineOfSightShownExactlyWhileUnblocked) {
  const Reference& ref = reference();
  const auto& tl = ref.obs->timeline;
  const auto ids = byId(readCzml(exported()));
  const double h_s = tl.step_s, end_s = h_s * (tl.epochs - 1);
  std::size_t lines_with_shows = 0;
  for (std::size_t k = 0; k < tl.sats.size(); ++k) {
    std::vector<int> epochs;
    std::vector<double> cn0;
    for (const auto& r : tl.rows)
      if (static_cast<std::size_t>(r.sat) == k) {
        epochs.push_back(r.epoch);
        cn0.push_back(r.los.cn0_dbhz);
      }
    std::vector<std::pair<double, double>> want;
    for (std::size_t a = 0; a < epochs.size();) {
      std::size_t b = a;
      while (b + 1 < epochs.size() && epochs[b + 1] == epochs[b] + 1) ++b;
      want.push_back({std::max(0.0, (epochs[a] - 0.5) * h_s), std::min(end_s, (epochs[b] + 0.5) * h_s)});
      a = b + 1;
    }
    const json& line = ids.at(lnss::czml::losId(tl.sats[k].id(), "ELFO"))["polyline"];
    std::vector<std::pair<double, double>> got;
    double covered_s = 0.0;
    for (const json& iv : line["show"]) {
      const std::string s = iv["interval"];
      const std::size_t slash = s.find('/');
      const double a_s = (parseIso(s.substr(0, slash)) - tl.start).toSeconds();
      const double b_s = (parseIso(s.substr(slash + 1)) - tl.start).toSeconds();
      EXPECT_NEAR(a_s, covered_s, 1e-6) << "show intervals must tile the span";
      covered_s = b_s;
      if (iv["boolean"].get<bool>()) got.push_back({a_s, b_s});
    }
    EXPECT_NEAR(covered_s, end_s, 1e-6);
    ASSERT_EQ(got.size(), want.size()) << tl.sats[k].id();
    for (std::size_t i = 0; i < got.size(); ++i) {
      EXPECT_NEAR(got[i].first, want[i].first, 1e-6) << tl.sats[k].id();
      EXPECT_NEAR(got[i].second, want[i].second, 1e-6) << tl.sats[k].id();
    }
    lines_with_shows += !want.empty();
    // The colour at each unblocked epoch is its C/N0 bin's.
    const double thr = ref.env->linkBudget().receiver().thresholdFor(tl.sats[k].system);
    for (std::size_t i = 0; i < epochs.size(); ++i) {
      const lnss::Epoch t = tl.start + lnss::Duration::seconds(epochs[i] * h_s);
      const json* hit = nullptr;
      for (const json& c : line["material"]["solidColor"]["color"]) {
        const std::string s = c["interval"];
        const std::size_t slash = s.find('/');
        if (parseIso(s.substr(0, slash)) <= t && t <= parseIso(s.substr(slash + 1))) hit = &c;
      }
      ASSERT_NE(hit, nullptr);
      const auto& want_rgba = lnss::czml::kCn0BinRgba[static_cast<std::size_t>(lnss::czml::cn0Bin(cn0[i], thr))];
      EXPECT_EQ((*hit)["rgba"], json(want_rgba)) << tl.sats[k].id() << " epoch " << epochs[i];
    }
  }
  EXPECT_GT(lines_with_shows, 10u) << "ELFO at the paper's epoch sees most of GPS";
}

// Oracle: the CZML schema's property names and types as scripts/check_czml.py restates them;
// a document with a misspelt property must fail it.
TEST(ExportCli, MatchesTheCzmlSchemaShape) {
  if (std::system("command -v python3 > /dev/null 2>&1") != 0) GTEST_SKIP() << "python3 not installed";
  const std::string checker = std::string(LNSS_SOURCE_DIR) + "/scripts/check_czml.py";
  const auto ok = lnss_test::runCommand("python3 " + checker + " " + (exported() / "scene.czml").string());
  EXPECT_EQ(ok.code, 0) << ok.out;
  json doc = readCzml(exported());
  doc[1]["position"]["interpolationDegre"] = 5;
  const fs::path bad = fresh("bad") / "scene.czml";
  fs::create_directories(bad.parent_path());
  std::ofstream(bad) << doc.dump();
  const auto r = lnss_test::runCommand("python3 " + checker + " " + bad.string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("interpolationDegre"), std::string::npos) << r.out;
}

TEST(ExportCli, BadInputExitsTwoNamingTheField) {
  const fs::path out = fresh("refused");
  struct Case {
    std::string args, field;
  };
  for (const Case& c : {Case{"--step-s 0", "--step-s"}, Case{"--step-s -60", "--step-s"},
                        Case{"--duration-days -1", "--duration-days"}, Case{"--duration-days 0.0001", "--duration-days"},
                        Case{"--satellite NOPE", "--satellite"}}) {
    const auto r = run("export --scene " + kElfo + " --out " + out.string() + " " + c.args);
    EXPECT_EQ(r.code, 2) << c.args << ": " << r.out;
    EXPECT_NE(r.out.find(c.field), std::string::npos) << c.args << ": " << r.out;
  }
  const auto r = run("export --scene /nonexistent/scene.toml --out " + out.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("/nonexistent/scene.toml"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out / "scene.czml"));
}

// The viewer page (web/viewer, CesiumJS from npm) in headless Chromium with SwiftShader WebGL,
// served by python3 -m http.server (browsers refuse workers and WebGL textures to file://).
// Oracle: what the picture must contain, by colour: the lunar map at the centre (grey:
// r ~ g ~ b), the LNSS path (kLnssPathRgba, magenta) and lines of sight (kCn0BinRgba).
// The legend box is hidden (?legend=0: its swatches have the same colours) and the widgets'
// strip at the bottom is left out.
TEST(ExportCli, ViewerScreenshotShowsMoonOrbitAndLinesOfSight) {
  const fs::path cesium = fs::path(LNSS_SOURCE_DIR) / "web/node_modules/cesium/Build/Cesium/Cesium.js";
  if (std::system("command -v chromium > /dev/null 2>&1") != 0) GTEST_SKIP() << "chromium not installed";
  if (!fs::exists(cesium)) GTEST_SKIP() << "no CesiumJS build (npm ci --prefix web; scripts/setup.sh deps does it)";
  const fs::path dir = fresh("viewer");
  const auto e = run("export --scene " + kElfo + " --duration-days " + std::to_string(kDurationDays) + " --viewer --out " + dir.string());
  ASSERT_EQ(e.code, 0) << e.out;
  for (const char* f : {"index.html", "viewer.js", "moon.jpg", "earth.jpg", "Cesium/Cesium.js", "Cesium/Widgets/widgets.css"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  // A free port: bind port 0, read it back, close (the server binds it a moment later).
  int port = 0;
  {
    const int s = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t len = sizeof a;
    ASSERT_EQ(::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
    ::getsockname(s, reinterpret_cast<sockaddr*>(&a), &len);
    port = ntohs(a.sin_port);
    ::close(s);
  }
  const pid_t server = ::fork();
  ASSERT_GE(server, 0);
  if (server == 0) {
    const std::string p = std::to_string(port);
    const int null_fd = ::open("/dev/null", O_WRONLY);  // the server's request log is noise here
    ::dup2(null_fd, STDOUT_FILENO);
    ::dup2(null_fd, STDERR_FILENO);
    ::execlp("python3", "python3", "-m", "http.server", p.c_str(), "--bind", "127.0.0.1", "--directory", dir.c_str(),
             static_cast<char*>(nullptr));
    ::_exit(127);
  }
  const fs::path shot = dir / "screenshot.png";
  std::string cmd;
  int rc = -1;
  for (int attempt = 0; attempt < 20 && rc != 0; ++attempt) {  // until the server answers
    ::usleep(250000);
    rc = std::system(("python3 -c \"import urllib.request as u; u.urlopen('http://127.0.0.1:" + std::to_string(port) +
                      "/index.html', timeout=2)\" > /dev/null 2>&1").c_str());
  }
  if (rc == 0) {
    cmd = "timeout 180 chromium --headless --no-sandbox --disable-gpu --use-angle=swiftshader --enable-unsafe-swiftshader "
          "--hide-scrollbars --window-size=1280,800 --virtual-time-budget=30000 --screenshot=" + shot.string() +
          " 'http://127.0.0.1:" + std::to_string(port) + "/index.html?legend=0&imagebitmap=0&range_km=12000' > /dev/null 2>&1";
    rc = std::system(cmd.c_str());
  }
  ::kill(server, SIGTERM);
  ::waitpid(server, nullptr, 0);
  ASSERT_EQ(rc, 0) << cmd;
  const lnss::render::Image img = lnss::render::readPng(shot);
  ASSERT_EQ(img.width, 1280);
  ASSERT_EQ(img.height, 800);
  const auto near = [](const std::uint8_t* p, const std::array<int, 4>& c, int tol) {
    return std::abs(p[0] - c[0]) <= tol && std::abs(p[1] - c[1]) <= tol && std::abs(p[2] - c[2]) <= tol;
  };
  // The Moon: at 12 000 km its disc is ~320 px across; the central 120 x 120 px are lunar map.
  int grey = 0;
  for (int y = 340; y < 460; ++y)
    for (int x = 580; x < 700; ++x) {
      const std::uint8_t* p = img.at(x, y);
      const int lo = std::min({p[0], p[1], p[2]}), hi = std::max({p[0], p[1], p[2]});
      grey += hi - lo <= 24 && lo >= 40 && hi <= 235;
    }
  EXPECT_GT(grey, 120 * 120 * 9 / 10) << "lunar-grey pixels at the centre";
  int path = 0, lines = 0;
  for (int y = 0; y < 800 - 140; ++y)
    for (int x = 0; x < 1280; ++x) {
      const std::uint8_t* p = img.at(x, y);
      path += near(p, lnss::czml::kLnssPathRgba, 60);
      for (const auto& c : lnss::czml::kCn0BinRgba) lines += near(p, c, 50);
    }
  EXPECT_GT(path, 400) << "LNSS path pixels";
  EXPECT_GT(lines, 400) << "line-of-sight pixels";
  std::cerr << "screenshot " << shot << ": " << grey << " grey centre, " << path << " path, " << lines << " line pixels\n";
}

// `lnss study` puts the viewer in its report folder: the page, the study's CZML (its orbits over
// the first day or the study's span if shorter) and CesiumJS, linked from report.html.
TEST(ExportCli, StudyReportFolderHoldsTheViewer) {
  const fs::path out = fresh("study");
  const auto r = run("study --scene " + std::string(LNSS_SOURCE_DIR) +
                     "/scenes/paper.toml --orbits ELFO LLO --clocks CSAC --m 5 --duration-days 0.5 --no-reconcile --quiet --out " +
                     out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* f : {"viewer/index.html", "viewer/viewer.js", "viewer/scene.czml", "viewer/moon.jpg", "viewer/earth.jpg"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  if (fs::exists(fs::path(LNSS_SOURCE_DIR) / "web/node_modules/cesium/Build/Cesium/Cesium.js"))
    EXPECT_TRUE(fs::exists(out / "viewer/Cesium/Cesium.js"));
  const auto ids = byId(readCzml(out / "viewer"));
  EXPECT_TRUE(ids.count("ELFO") && ids.count("LLO") && ids.count("los-G01-LLO") && !ids.count("PCO"));
  EXPECT_EQ(ids.at("document")["clock"]["interval"], "2025-11-09T00:00:00.000000Z/2025-11-09T12:00:00.000000Z");  // 0.5 d
  EXPECT_NE(lnss_test::slurp((out / "report.html").string()).find("href=\"viewer/index.html\""), std::string::npos);
}
