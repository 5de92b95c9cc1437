#include "lnss/study/report.hpp"
#include "lnss/timing/error_model.hpp"
#include "lnss/timing/run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

#include "lnss/core/atomic_file.hpp"
#include "lnss/core/error.hpp"
#include "lnss/core/units.hpp"

namespace lnss::study {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string num(double v, int prec) {
  std::ostringstream o;
  if (v != 0 && (std::abs(v) < 1e-3 || std::abs(v) >= 1e6)) o << std::scientific << std::setprecision(prec - 1) << v;
  else o << std::fixed << std::setprecision(prec) << v;
  return o.str();
}

const PaperVisibility* paperVis(const std::string& orbit) {
  for (const auto& p : kPaperVisibility)
    if (orbit == p.orbit) return &p;
  return nullptr;
}

int paperOrbitIndex(const std::string& orbit) {
  for (int i = 0; i < 4; ++i)
    if (orbit == kPaperOrbits[i]) return i;
  return -1;
}

const PaperTiming* paperTiming(const std::string& clock) {
  for (const auto& p : kPaperTiming)
    if (clock == p.clock) return &p;
  return nullptr;
}

// A tiny table model rendered both as Markdown and HTML.
struct Table {
  std::string title, note;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

// The GNSS-comparison pairs: each GPS-only case with the study's GPS + Galileo case of the same
// orbit, clock, m and seed (cases without a partner are left out).
std::vector<std::pair<const json*, const json*>> gnssPairs(const json& results) {
  std::vector<std::pair<const json*, const json*>> out;
  if (!results.contains("gnss_comparison")) return out;
  for (const json& g : results.at("gnss_comparison"))
    for (const json& c : results.at("cases"))
      if (c.at("orbit") == g.at("orbit") && c.at("clock") == g.at("clock") && c.at("m") == g.at("m") && c.at("seed") == g.at("seed")) {
        out.emplace_back(&g, &c);
        break;
      }
  return out;
}

std::vector<Table> buildTables(const json& results) {
  std::vector<Table> t;
  const json& s = results.at("settings");
  const std::vector<std::string> orbits = s.at("orbits");
  const std::vector<std::string> clocks = s.at("clocks");
  const std::vector<int> ms = s.at("m");
  std::map<std::string, json> vis;  // per orbit, from the first case
  for (const json& c : results.at("cases")) vis.emplace(c.at("orbit"), c);
  const json& agg = results.at("aggregates");
  auto find = [&](const std::string& o, const std::string& c, int m) -> const json* {
    for (const json& a : agg)
      if (a.at("orbit") == o && a.at("clock") == c && a.at("m") == m) return &a;
    return nullptr;
  };

  Table v{"Table 3 — visibility and maximum ECOP (60 s grid)",
          "paper: STK + MATLAB (Bhamidipati, Mina & Gao, Table 3); ours: lnss, same grid and tracking rule",
          {"orbit", "max ECOP [s] paper", "max ECOP [s] ours", "≥1 visible [%] paper", "≥1 visible [%] ours",
           "≥4 visible [%] paper", "≥4 visible [%] ours"},
          {}};
  for (const std::string& o : orbits) {
    const PaperVisibility* p = paperVis(o);
    auto it = vis.find(o);
    if (it == vis.end()) continue;
    const json& c = it->second;
    v.rows.push_back({o, p ? num(p->max_ecop_s, 0) : "–", num(c.at("max_ecop_s"), 0), p ? num(p->ge1_percent, 1) : "–",
                      num(c.at("visible_ge1_percent"), 2), p ? num(p->ge4_percent, 1) : "–", num(c.at("visible_ge4_percent"), 2)});
  }
  t.push_back(v);

  Table r{"Table 4 — RMS timing error at m = 5 (T_meas = 5 min)",
          "paper / ours; bias in µs, drift in ns/s; ours: mean over seeds",
          {"clock", "error"},
          {}};
  for (const std::string& o : orbits) r.header.push_back(o + " paper / ours");
  const bool has5 = std::find(ms.begin(), ms.end(), 5) != ms.end();
  if (has5)
    for (const std::string& c : clocks) {
      const PaperTiming* p = paperTiming(c);
      for (int which = 0; which < 2; ++which) {
        std::vector<std::string> row = {c, which == 0 ? "bias [µs]" : "drift [ns/s]"};
        for (const std::string& o : orbits) {
          const int oi = paperOrbitIndex(o);
          const json* a = find(o, c, 5);
          const std::string theirs = p && oi >= 0 ? num(which == 0 ? p->bias_us[oi] : p->drift_ns_per_s[oi], 4) : "–";
          const std::string ours = a ? num(a->at(which == 0 ? "rms_bias_us" : "rms_drift_ns_per_s").at("mean"), 4) : "–";
          row.push_back(theirs + " / " + ours);
        }
        r.rows.push_back(row);
      }
    }
  t.push_back(r);

  // The reconciliation: the same cases under each named error model, cumulatively.
  if (results.contains("reconciliation") && !results.at("reconciliation").empty()) {
    const json& rec = results.at("reconciliation");
    const std::vector<std::string>& models = timing::namedErrorModels();
    int m = 0;
    for (const json& c : rec) m = c.at("m").get<int>();
    Table q{"Table 4 reconciliation — RMS bias [µs] at m = " + std::to_string(m) + ", one error source at a time",
            "paper: Table 4; ours under each error model (timing/error_model.hpp), cumulatively: paper = every error "
            "white, gps = + correlated GPS broadcast errors, ephemeris = + common-mode correlated LNSS ephemeris error, "
            "relativity-ignored = + proper time and Shapiro delay not modelled, realistic = relativity modelled; "
            "first seed; mean NEES of the 2 (or 3) clock states in brackets",
            {"clock", "orbit", "paper's Table 4"},
            {}};
    for (const std::string& name : models) q.header.push_back(name);
    auto cell = [&](const std::string& o, const std::string& c, const std::string& model) -> const json* {
      for (const json& x : rec)
        if (x.at("orbit") == o && x.at("clock") == c && x.at("error_model") == model) return &x;
      return nullptr;
    };
    for (const std::string& c : clocks)
      for (const std::string& o : orbits) {
        const PaperTiming* p = paperTiming(c);
        const int oi = paperOrbitIndex(o);
        std::vector<std::string> row = {c, o, p && oi >= 0 && m == 5 ? num(p->bias_us[oi], 4) : "–"};
        for (const std::string& name : models) {
          const json* x = cell(o, c, name);
          row.push_back(x ? num(x->at("rms_bias_us").get<double>(), 4) + " (" + num(x->at("mean_nees").get<double>(), 2) + ")"
                          : "–");
        }
        q.rows.push_back(row);
      }
    t.push_back(q);
  }

  // GPS only against GPS + Galileo (scenes with Galileo): the same orbit, clock, m and seed.
  if (const auto pairs = gnssPairs(results); !pairs.empty()) {
    Table gv{"GPS only against GPS + Galileo — visibility (60 s grid)",
            "the same timeline: GPS satellites alone, and GPS with Galileo E1 (scene [constellation] systems)",
            {"orbit", "≥1 visible [%] GPS", "≥1 visible [%] GPS+Galileo", "≥4 visible [%] GPS", "≥4 visible [%] GPS+Galileo",
             "max ECOP [s] GPS", "max ECOP [s] GPS+Galileo"},
            {}};
    Table q{"GPS only against GPS + Galileo — RMS bias [µs] and lunar UERE [m]",
            "first seed, m as in the GNSS comparison cases; Galileo ranges carry their own broadcast errors and the "
            "residual of the broadcast GPS-Galileo time offset (timing/error_model.hpp)",
            {"orbit", "clock", "m", "RMS bias GPS", "RMS bias GPS+Galileo", "UERE GPS", "UERE GPS+Galileo"},
            {}};
    std::vector<std::string> seen;
    for (const auto& [gp, c] : pairs) {
      const json& g = *gp;
      const std::string o = g.at("orbit");
      if (std::find(seen.begin(), seen.end(), o) == seen.end()) {
        seen.push_back(o);
        gv.rows.push_back({o, num(g.at("visible_ge1_percent"), 2), num(c->at("visible_ge1_percent"), 2),
                          num(g.at("visible_ge4_percent"), 2), num(c->at("visible_ge4_percent"), 2), num(g.at("max_ecop_s"), 0),
                          num(c->at("max_ecop_s"), 0)});
      }
      q.rows.push_back({o, g.at("clock"), std::to_string(g.at("m").get<int>()), num(g.at("rms_bias_us"), 4),
                        num(c->at("rms_bias_us"), 4), num(g.at("lunar_uere_m"), 3), num(c->at("lunar_uere_m"), 3)});
    }
    t.push_back(gv);
    t.push_back(q);
  }

  // Navigation from Earth-GNSS (--navigate): the orbit's own ephemeris error in the timing case.
  if (results.contains("navigation") && !results.at("navigation").empty()) {
    Table nv{"Orbit determination from Earth-GNSS and the lunar UERE it gives",
             "navigation filter (lnss navigate, one run, after a settling day): RMS position error, along and across "
             "the Earth direction, clock bias and NEES (8 states); then the timing filter at the same m with that "
             "position error as the LNSS ephemeris error, and the lunar UERE with s_eph = the navigation RMS, beside "
             "the study's case with the paper's s_eph = 3 m",
             {"orbit", "clock", "RMS position [m]", "along / across Earth [m]", "clock bias [µs]", "NEES",
              "UERE [m], navigated", "UERE [m], 3 m assumed"},
             {}};
    for (const json& n : results.at("navigation")) {
      const json& nav = n.at("navigation");
      const json* base = find(n.at("orbit"), n.at("clock"), n.at("m").get<int>());
      nv.rows.push_back({n.at("orbit"), n.at("clock"), num(nav.at("rms_position_m"), 2),
                         num(nav.at("rms_along_earth_m"), 2) + " / " + num(nav.at("rms_across_earth_m"), 2),
                         num(nav.at("rms_clock_bias_us"), 4), num(nav.at("mean_nees"), 2), num(n.at("lunar_uere_m"), 2),
                         base ? num(base->at("lunar_uere_m").at("mean"), 2) : "–"});
    }
    t.push_back(nv);
  }

  // The scene's lunar-surface users (a scene with [[users]] or a [user_grid]).
  if (results.contains("coverage")) {
    const json& c = results.at("coverage");
    Table cv{"Lunar-surface users: availability, DOP and position error",
             "every site of the scene's [[users]] and [user_grid] (" + std::to_string(c.at("sites").get<int>()) + " sites, " +
                 c.at("terrain").get<std::string>() + "), each LNSS satellite's UERE from the study's own case; over the "
                 "sites: mean (min – max); the named sites below",
             {"sites", "≥ 4 visible [%]", "PDOP mean", "PDOP 95 %", "longest outage of a fix [min]", "position error 95 % [m]"},
             {}};
    auto mm = [&](const json& x, double scale, int prec) {
      return num(x.at("mean").get<double>() * scale, prec) + " (" + num(x.at("min").get<double>() * scale, prec) + " – " +
             num(x.at("max").get<double>() * scale, prec) + ")";
    };
    const json& o = c.at("over_sites");
    cv.rows.push_back({"all", mm(o.at("availability_ge4_percent"), 1, 2), mm(o.at("pdop_mean"), 1, 1), mm(o.at("pdop_p95"), 1, 1),
                       mm(o.at("max_outage_s"), 1.0 / 60.0, 0), mm(o.at("position_error_p95_m"), 1, 0)});
    for (auto it = c.at("named_sites").begin(); it != c.at("named_sites").end(); ++it) {
      const json& x = it.value();
      cv.rows.push_back({it.key(), num(x.at("availability_ge4_percent"), 2), num(x.at("pdop_mean"), 1), num(x.at("pdop_p95"), 1),
                         num(x.at("max_outage_s").get<double>() / 60.0, 0), num(x.at("position_error_p95_m"), 0)});
    }
    t.push_back(cv);
  }

  Table u{"Lunar UERE [m] by measurement update rate", "sqrt(s_clk² + 0.15² + 3² + 0.1²), s_clk the RMS bias error; mean over seeds",
          {"orbit", "clock"}, {}};
  for (int m : ms) u.header.push_back("m = " + std::to_string(m));
  for (const std::string& o : orbits)
    for (const std::string& c : clocks) {
      std::vector<std::string> row = {o, c};
      for (int m : ms) {
        const json* a = find(o, c, m);
        row.push_back(a ? num(a->at("lunar_uere_m").at("mean"), 2) : "–");
      }
      u.rows.push_back(row);
    }
  t.push_back(u);
  return t;
}

std::string markdown(const Table& t) {
  std::ostringstream o;
  o << "## " << t.title << "\n\n" << t.note << "\n\n|";
  for (const auto& h : t.header) o << ' ' << h << " |";
  o << "\n|";
  for (std::size_t i = 0; i < t.header.size(); ++i) o << "---|";
  o << '\n';
  for (const auto& r : t.rows) {
    o << '|';
    for (const auto& c : r) o << ' ' << c << " |";
    o << '\n';
  }
  o << '\n';
  return o.str();
}

std::string escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else o += c;
  }
  return o;
}

std::string html(const Table& t) {
  std::ostringstream o;
  o << "<h2>" << escape(t.title) << "</h2>\n<p class=\"note\">" << escape(t.note) << "</p>\n<table>\n<tr>";
  for (const auto& h : t.header) o << "<th>" << escape(h) << "</th>";
  o << "</tr>\n";
  for (const auto& r : t.rows) {
    o << "<tr>";
    for (const auto& c : r) o << "<td>" << escape(c) << "</td>";
    o << "</tr>\n";
  }
  o << "</table>\n";
  return o.str();
}

}  // namespace

void writeVisibilityPlotData(const fs::path& dir, const std::string& orbit, const visibility::Timeline& tl) {
  // Full span: the visible count every 5th epoch (a 61-day figure cannot show more) and the
  // ECOPs as [start, stop] runs of empty grid epochs; zoom: every epoch of the first 2 days.
  std::string full = "# t_days visible_count\n", zoom = full, ecop = "# start_days stop_days\n";
  char buf[64];
  const int zoom_epochs = static_cast<int>(2.0 * units::kDay / tl.step_s);
  int run_start = -1;
  for (int i = 0; i < tl.epochs; ++i) {
    const int n = std::snprintf(buf, sizeof buf, "%.6f %d\n", i * tl.step_s / units::kDay, tl.visible_count[i]);
    if (i % 5 == 0) full.append(buf, static_cast<std::size_t>(n));
    if (i <= zoom_epochs) zoom.append(buf, static_cast<std::size_t>(n));
    const bool empty = tl.visible_count[i] == 0;
    if (empty && run_start < 0) run_start = i;
    if ((!empty || i == tl.epochs - 1) && run_start >= 0) {
      const int stop = empty ? i + 1 : i;  // the run covers epochs [run_start, stop)
      const int m = std::snprintf(buf, sizeof buf, "%.6f %.6f\n", run_start * tl.step_s / units::kDay,
                                  stop * tl.step_s / units::kDay);
      ecop.append(buf, static_cast<std::size_t>(m));
      run_start = -1;
    }
  }
  writeFileAtomically(dir / ("visible_" + orbit + ".dat"), full);
  writeFileAtomically(dir / ("visible_2d_" + orbit + ".dat"), zoom);
  writeFileAtomically(dir / ("ecop_" + orbit + ".dat"), ecop);
}

void writeNavigationPlotData(const fs::path& dir, const std::string& orbit, const std::string& clock,
                             const navigation::NavSeries& s) {
  std::string o = "# " + clock + ": t_days position_error_m position_3sigma_m along_earth_m bias_error_m bias_3sigma_m\n";
  char buf[160];
  for (std::size_t k = 0; k < s.t_s.size(); k += 30) {
    const auto& e = s.position_error_m[k];
    const int n = std::snprintf(buf, sizeof buf, "%.6f %.6g %.6g %.6g %.6g %.6g\n", s.t_s[k] / units::kDay,
                                std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]), s.position_3sigma_m[k], s.along_earth_m[k],
                                s.bias_error_m[k], s.bias_3sigma_m[k]);
    o.append(buf, static_cast<std::size_t>(n));
  }
  writeFileAtomically(dir / ("navigation_" + orbit + ".dat"), o);
}

std::vector<std::string> coverageMaps(const fs::path& dir, const pipeline::CoverageResult& c) {
  const fs::path pd = dir / "plots";
  fs::create_directories(pd / "data");
  bool south = true, north = true;
  for (const coverage::Site& s : c.sites) {
    south = south && s.lat_rad <= -units::kPi / 3.0;
    north = north && s.lat_rad >= units::kPi / 3.0;
  }
  const bool polar = south || north;
  // Polar stereographic from the nearer pole (Snyder 1987, eq. 21-33 on a sphere):
  // rho = 2 R tan(45 deg - |lat| / 2), x = rho sin(lon), y = -/+ rho cos(lon) [km].
  std::string d = "# x y availability_ge4_percent pdop_mean position_error_p95_m pdop_median\n";
  char buf[160];
  for (std::size_t i = 0; i < c.sites.size(); ++i) {
    const coverage::Site& s = c.sites[i];
    const coverage::SiteMetrics& m = c.metrics[i];
    double x = s.lon_rad / units::kDegree, y = s.lat_rad / units::kDegree;
    if (polar) {
      const double rho = 2.0 * coverage::kMoonRadius_m * 1e-3 * std::tan(units::kPi / 4.0 - std::abs(s.lat_rad) / 2.0);
      x = rho * std::sin(s.lon_rad);
      y = (south ? 1.0 : -1.0) * rho * std::cos(s.lon_rad);
    }
    const int n = std::snprintf(buf, sizeof buf, "%.4f %.4f %.4f %.5g %.5g %.5g\n", x, y, m.availability_ge4_percent, m.pdop_mean,
                                m.position_error_p95_m, m.pdop_median);
    d.append(buf, static_cast<std::size_t>(n));
  }
  writeFileAtomically(pd / "data" / "coverage_sites.dat", d);
  std::ostringstream gp;
  gp << "set terminal pngcairo noenhanced size 900,800 font 'DejaVu Sans,11'\nset size ratio -1\nset grid\n"
     << "set palette defined (0 '#440154', 1 '#3b528b', 2 '#21918c', 3 '#5ec962', 4 '#fde725')\n"
     << (polar ? std::string("set xlabel 'x [km] (") + (south ? "south" : "north") +
                     " polar stereographic, lon 0 up)'\nset ylabel 'y [km]'\n"
               : "set xlabel 'longitude [deg]'\nset ylabel 'latitude [deg]'\n");
  std::vector<std::string> pngs;
  // The mean PDOP is dominated by a few near-degenerate epochs; the median shows the usual geometry.
  const std::pair<int, const char*> metrics[] = {
      {3, "availability_ge4_percent"}, {4, "pdop_mean"}, {6, "pdop_median"}, {5, "position_error_p95_m"}};
  for (const auto& [col, name] : metrics) {
    const std::string png = std::string("coverage_") + name + ".png";
    gp << "set output '" << png << "'\nset title '" << name << " per site (" << c.sites.size() << " sites, "
       << c.lnss.size() << " LNSS satellites, " << c.epochs << " epochs)'\n"
       << "plot 'data/coverage_sites.dat' using 1:2:" << col << " with points pt 7 ps 0.9 palette notitle\n";
    pngs.push_back("plots/" + png);
  }
  writeFileAtomically(pd / "coverage.gp", gp.str());
  const std::string cmd = "cd '" + pd.string() + "' && gnuplot coverage.gp > coverage_gnuplot.log 2>&1";
  if (std::system(cmd.c_str()) != 0)
    throw Error("gnuplot failed or is missing (Debian: gnuplot-nox); see " + (pd / "coverage_gnuplot.log").string());
  return pngs;
}

json aggregate(const json& cases) {
  std::map<std::tuple<std::string, std::string, int>, std::vector<const json*>> groups;
  std::vector<std::tuple<std::string, std::string, int>> order;
  for (const json& c : cases) {
    auto key = std::make_tuple(c.at("orbit").get<std::string>(), c.at("clock").get<std::string>(), c.at("m").get<int>());
    if (!groups.count(key)) order.push_back(key);
    groups[key].push_back(&c);
  }
  json out = json::array();
  for (const auto& key : order) {
    const auto& g = groups[key];
    json a = {{"orbit", std::get<0>(key)}, {"clock", std::get<1>(key)}, {"m", std::get<2>(key)}, {"seeds", g.size()}};
    for (const char* metric : {"rms_bias_us", "rms_drift_ns_per_s", "lunar_uere_m"}) {
      std::vector<double> v;
      for (const json* c : g) v.push_back(c->at(metric).get<double>());
      const timing::Spread sp = timing::spread(v);
      a[metric] = {{"mean", sp.mean}, {"std", sp.std}, {"min", sp.min}, {"max", sp.max}};
    }
    out.push_back(a);
  }
  return out;
}

std::string tablesMarkdown(const json& results) {
  std::ostringstream o;
  o << "# lnss case study — tables\n\nScene `" << results.at("scene").get<std::string>() << "` (SHA-256 "
    << results.at("scene_sha256").get<std::string>().substr(0, 16) << "…), lnss " << results.at("lnss_version").get<std::string>()
    << ", " << results.at("cases").size() << " cases, " << results.at("failures").size() << " failed.\n\n";
  for (const Table& t : buildTables(results)) o << markdown(t);
  return o.str();
}

std::vector<std::string> makePlots(const fs::path& dir, const json& results) {
  const fs::path pd = dir / "plots";
  fs::create_directories(pd);
  const json& s = results.at("settings");
  const std::vector<std::string> orbits = s.at("orbits"), clocks = s.at("clocks");
  const std::vector<int> ms = s.at("m");
  const double drift_from_days = filterFigureDriftFrom_days(s.at("duration_s").get<double>() / units::kDay);
  std::vector<std::string> pngs;
  std::ostringstream gp;
  gp << "set terminal pngcairo noenhanced size 1200,500 font 'DejaVu Sans,11'\nset grid\nset key top right\n";
  for (const std::string& o : orbits) {
    bool have = true;
    for (const char* f : {"visible_", "visible_2d_", "ecop_"}) have = have && fs::exists(pd / "data" / (std::string(f) + o + ".dat"));
    if (!have) continue;
    for (int zoom = 0; zoom < 2; ++zoom) {
      const std::string data = std::string(zoom ? "data/visible_2d_" : "data/visible_") + o + ".dat";
      const std::string png = std::string(zoom ? "visibility_zoom_" : "visibility_") + o + ".png";
      gp << "set output '" << png << "'\nset title '" << o << ": visible GPS satellites" << (zoom ? " (first 2 days)" : "")
         << "; red: ECOP (none visible)'\nset xlabel 'time since start [days]'\nset ylabel 'visible satellites'\n"
         << "set yrange [0:14]\n" << (zoom ? "set xrange [0:2]\n" : "set xrange [*:*]\n") << "set style fill solid 0.35 noborder\n"
         << "plot 'data/ecop_" << o << ".dat' using (($1+$2)/2):(7):(($2-$1)/2):(7) with boxxyerror lc rgb '#d62728' title 'ECOP', '"
         // The full span's 17 600 points as small filled squares (pt 5; a filled circle, pt 7, is
         // the same pixel or two at this size and costs cairo 2.5x the time), the zoom's as circles.
         << data << "' using 1:2 with points " << (zoom ? "pt 7 ps 0.5" : "pt 5 ps 0.2") << " lc rgb '#1f77b4' title 'visible'\n";
      pngs.push_back("plots/" + png);
    }
    if (fs::exists(pd / "data" / ("navigation_" + o + ".dat"))) {
      const std::string data = "data/navigation_" + o + ".dat";
      const std::string png = "navigation_" + o + ".png";
      gp << "set output '" << png << "'\nset xrange [*:*]\nset yrange [*:*]\nset multiplot layout 1,2 title '" << o
         << ": orbit determination from Earth-GNSS (" << clocks.front() << ")'\nset title 'position error'\nset xlabel 'days'\n"
         << "set ylabel 'm'\nset logscale y\nplot '" << data << "' u 1:2 w l lc rgb '#1f77b4' t '|error|', '' u 1:3 w l lc rgb '#7f7f7f' t '3 sigma'\n"
         << "unset logscale y\nset title 'along the Earth direction and clock bias'\n"
         << "plot '" << data << "' u 1:4 w l lc rgb '#2ca02c' t 'along-Earth error', '' u 1:5 w l lc rgb '#ff7f0e' t 'clock-bias error'\n"
         << "unset multiplot\n";
      pngs.push_back("plots/" + png);
    }
    for (const std::string& c : clocks) {
      const std::string data = "data/filter_" + o + "_" + c + "_m5.dat";
      if (!fs::exists(pd / data)) continue;
      const std::string png = "filter_" + o + "_" + c + ".png";
      gp << "set output '" << png << "'\nset xrange [*:*]\nset yrange [*:*]\nset multiplot layout 1,2 title '" << o << ", " << c
         << ", m = 5: estimation error and 3-sigma'\nset title 'clock bias'\nset xlabel 'days'\nset ylabel 'm'\n"
         // The data blocks are the series' min/max envelopes (study.cpp writeSeries), the drift's
         // from filterFigureDriftFrom_days on, the 3-sigma's with its negative as column 3:
         // plain columns, no `using` expression (gnuplot evaluates one per point, under its
         // floating-point signal handler; one figure 0.113 -> 0.097 s with gnuplot's start, the same picture).
         << "plot '" << data << "' index 0 u 1:2 w l lc rgb '#1f77b4' t 'error', '' index 1 u 1:2 w l lc rgb '#7f7f7f' t '+3 sigma', '' index 1 u 1:3 w l lc rgb '#7f7f7f' t '-3 sigma'\n"
         << "set title 'clock drift"
         << (drift_from_days > 0 ? " (after the first " + std::to_string(static_cast<int>(drift_from_days * 24.0)) + " h of convergence)" : std::string())
         << "'\nset ylabel 'm/s'\n"
         << "plot '" << data << "' index 2 u 1:2 w l lc rgb '#ff7f0e' t 'error', '' index 3 u 1:2 w l lc rgb '#7f7f7f' t '+3 sigma', '' index 3 u 1:3 w l lc rgb '#7f7f7f' t '-3 sigma'\n"
         << "unset multiplot\n";
      pngs.push_back("plots/" + png);
    }
  }
  // UERE: bars per orbit x clock for each m, and UERE against m.
  std::ostringstream bars;
  bars << "# orbit";
  for (const std::string& c : clocks) bars << ' ' << c;
  bars << '\n';
  std::map<std::tuple<std::string, std::string, int>, double> uere;
  for (const json& a : results.at("aggregates")) uere[{a.at("orbit"), a.at("clock"), a.at("m")}] = a.at("lunar_uere_m").at("mean");
  // A rate with no successful case (every one of its runs failed) has no bars: its figure is
  // left out rather than failing gnuplot ("No valid points in histogram") and with it the
  // report that lists the failures.
  const auto anyAt = [&](int m) {
    for (const auto& [key, v] : uere)
      if (std::get<2>(key) == m && std::isfinite(v)) return true;
    return false;
  };
  for (int m : ms) {
    if (!anyAt(m)) continue;
    std::ostringstream d;
    d << "orbit";
    for (const std::string& c : clocks) d << ' ' << c;
    d << '\n';
    for (const std::string& o : orbits) {
      d << o;
      for (const std::string& c : clocks) d << ' ' << (uere.count({o, c, m}) ? uere[{o, c, m}] : NAN);
      d << '\n';
    }
    writeFileAtomically(pd / "data" / ("uere_m" + std::to_string(m) + ".dat"), d.str());
    const std::string png = "uere_m" + std::to_string(m) + ".png";
    gp << "set output '" << png << "'\nset title 'lunar UERE, m = " << m << " (T_meas = " << m
       << " min)'\nset xlabel ''\nset ylabel 'lunar UERE [m]'\nset xrange [*:*]\nset yrange [0:*]\nset style data histograms\n"
       << "set style histogram clustered gap 1\nset style fill solid 0.8 border -1\nset boxwidth 0.9 relative\nset key autotitle columnhead\nplot ";
    for (std::size_t i = 0; i < clocks.size(); ++i)
      gp << (i ? ", " : "") << "'data/uere_m" << m << ".dat' using " << i + 2 << (i == 0 ? ":xtic(1)" : "");
    gp << "\nset style data lines\nset key noautotitle\n";
    pngs.push_back("plots/" + png);
  }
  if (std::any_of(ms.begin(), ms.end(), anyAt)) {
    std::ostringstream d;
    for (const std::string& o : orbits)
      for (const std::string& c : clocks) {
        d << "# " << o << ' ' << c << '\n';
        for (int m : ms) d << m << ' ' << (uere.count({o, c, m}) ? uere[{o, c, m}] : NAN) << '\n';
        d << "\n\n";
      }
    writeFileAtomically(pd / "data" / "uere_vs_m.dat", d.str());
    gp << "set output 'uere_vs_m.png'\nset title 'lunar UERE against the update-rate multiple m'\nset xlabel 'm (T_meas = m x 60 s)'\n"
       // Up to 80 (the paper's m = 60 with room), or past the study's largest m: a point
       // outside the range leaves gnuplot no valid point and fails the figures.
       << "set ylabel 'lunar UERE [m]'\nset logscale x\nset xrange [0.8:" << std::max(80.0, 1.25 * *std::max_element(ms.begin(), ms.end()))
       << "]\nset yrange [0:*]\nset key outside right\nplot ";
    int idx = 0;
    for (const std::string& o : orbits)
      for (const std::string& c : clocks)
      {
        gp << (idx ? ", " : "") << "'data/uere_vs_m.dat' index " << idx << " with linespoints title '" << o << " " << c << "'";
        ++idx;
      }
    gp << "\nunset logscale x\n";
    pngs.push_back("plots/uere_vs_m.png");
  }
  // GPS only against GPS + Galileo: >= 4 visible and the maximum ECOP per orbit.
  if (const auto pairs = gnssPairs(results); !pairs.empty()) {
    std::ostringstream d;
    d << "orbit ge4_gps ge4_gps_galileo max_ecop_min_gps max_ecop_min_gps_galileo\n";
    std::vector<std::string> seen;
    for (const auto& [g, c] : pairs) {
      const std::string o = g->at("orbit");
      if (std::find(seen.begin(), seen.end(), o) != seen.end()) continue;
      seen.push_back(o);
      d << o << ' ' << g->at("visible_ge4_percent").get<double>() << ' ' << c->at("visible_ge4_percent").get<double>() << ' '
        << g->at("max_ecop_s").get<double>() / 60.0 << ' ' << c->at("max_ecop_s").get<double>() / 60.0 << '\n';
    }
    writeFileAtomically(pd / "data" / "gnss_comparison.dat", d.str());
    gp << "set output 'gnss_comparison.png'\nset xrange [*:*]\nset yrange [0:*]\nset multiplot layout 1,2 title "
       << "'GPS only against GPS + Galileo'\nset style data histograms\nset style histogram clustered gap 1\n"
       << "set style fill solid 0.8 border -1\nset boxwidth 0.9 relative\nset xlabel ''\n"
       << "set title '>= 4 satellites visible'\nset ylabel 'time [%]'\n"
       << "plot 'data/gnss_comparison.dat' using 2:xtic(1) title 'GPS', '' using 3 title 'GPS + Galileo'\n"
       << "set title 'longest outage (max ECOP)'\nset ylabel 'minutes'\n"
       << "plot 'data/gnss_comparison.dat' using 4:xtic(1) title 'GPS', '' using 5 title 'GPS + Galileo'\n"
       << "unset multiplot\nset style data lines\n";
    pngs.push_back("plots/gnss_comparison.png");
  }
  // Two gnuplot processes (every figure sets its own ranges and styles, so the script splits at
  // any "set output"): the figures are the last stage and the machine has two cores.
  const std::string all = gp.str();
  const std::string header = all.substr(0, all.find("set output"));
  std::vector<std::string> figures;
  for (std::size_t at = all.find("set output"); at != std::string::npos;) {
    const std::size_t next = all.find("set output", at + 1);
    figures.push_back(all.substr(at, next == std::string::npos ? std::string::npos : next - at));
    at = next;
  }
  std::string scripts[2] = {header, header};
  for (std::size_t i = 0; i < figures.size(); ++i) scripts[i % 2] += figures[i];
  writeFileAtomically(pd / "plots_a.gp", scripts[0]);
  writeFileAtomically(pd / "plots_b.gp", scripts[1]);
  const std::string cmd = "cd '" + pd.string() +
                          "' && { gnuplot plots_a.gp > gnuplot_a.log 2>&1 & gnuplot plots_b.gp > gnuplot_b.log 2>&1; b=$?; wait $!; a=$?; "
                          "[ $a -eq 0 ] && [ $b -eq 0 ]; }";
  if (std::system(cmd.c_str()) != 0)
    throw Error("gnuplot failed or is missing (Debian: gnuplot-nox); see " + (pd / "gnuplot_a.log").string() + " and _b.log");
  return pngs;
}

std::string reportHtml(const fs::path& dir, const json& results, const json& provenance, const std::vector<std::string>& plots) {
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>lnss case study</title>\n<style>\n"
       "body{font-family:'DejaVu Sans',sans-serif;margin:2em;max-width:1300px;color:#222}table{border-collapse:collapse;"
       "margin:0.5em 0 1.5em}td,th{border:1px solid #bbb;padding:3px 8px;text-align:right}th{background:#eee}"
       "td:first-child,th:first-child{text-align:left}img{max-width:100%;border:1px solid #ddd;margin:4px 0}"
       ".note{color:#555;font-size:90%}pre{background:#f6f6f6;padding:8px;font-size:85%;overflow-x:auto}\n"
       "</style></head><body>\n<h1>lnss — time transfer from Earth-GPS to lunar orbits: case study</h1>\n";
  const json& s = results.at("settings");
  o << "<p>Scene <code>" << escape(results.at("scene")) << "</code>, start " << escape(s.at("start_utc")) << " UTC, "
    << s.at("duration_s").get<double>() / units::kDay << " days, step " << s.at("step_s").get<double>() << " s; "
    << results.at("cases").size() << " cases (" << results.at("failures").size() << " failed); lnss "
    << escape(results.at("lnss_version")) << ".</p>\n";
  for (const Table& t : buildTables(results)) o << html(t);
  o << "<h2>Figures</h2>\n";
  for (const std::string& p : plots) o << "<div><img src=\"" << escape(p) << "\" alt=\"" << escape(p) << "\"></div>\n";
  if (fs::exists(dir / "renders")) {
    o << "<h2>Renders</h2>\n";
    std::vector<std::string> r;
    for (const auto& e : fs::directory_iterator(dir / "renders"))
      if (e.path().extension() == ".png") r.push_back("renders/" + e.path().filename().string());
    std::sort(r.begin(), r.end());
    for (const std::string& p : r) o << "<div><img src=\"" << escape(p) << "\" alt=\"" << escape(p) << "\"></div>\n";
  }
  if (fs::exists(dir / "viewer" / "index.html"))  // lnss study's 3D viewer (lnss/czml/czml.hpp)
    o << "<h2>3D viewer</h2>\n<p><a href=\"viewer/index.html\">viewer/index.html</a>: the scene's orbits, the GPS "
         "constellation, the Earth and the lines of sight over the first day on a Moon globe (CesiumJS, offline). Open "
         "it through a local web server: <code>python3 -m http.server -d viewer</code>, then "
         "<code>localhost:8000</code>.</p>\n";
  o << "<h2>Scene parameters and provenance</h2>\n<pre>" << escape(provenance.dump(2)) << "</pre>\n";
  if (!results.at("failures").empty())
    o << "<h2>Failed cases</h2>\n<pre>" << escape(results.at("failures").dump(2)) << "</pre>\n";
  o << "</body></html>\n";
  return o.str();
}

}  // namespace lnss::study
