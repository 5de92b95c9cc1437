#include "lnss/pipeline/products.hpp"

#include <algorithm>
#include <cstdio>

#include "lnss/core/atomic_file.hpp"
#include "lnss/core/constants.hpp"
#include "lnss/core/error.hpp"
#include "lnss/orbit/oem.hpp"

#ifndef LNSS_VERSION
#define LNSS_VERSION "0.0.0"
#endif

namespace lnss::pipeline {
using nlohmann::json;

nlohmann::json writeStates(const Environment& env, const RunSpan& span, const std::filesystem::path& out_dir) {
  const scene::SceneSettings& s = env.scene();
  std::filesystem::create_directories(out_dir);
  const TimeGrid grid = TimeGrid::inclusive(span.start, span.stop(), span.step);

  std::string bodies = "utc,body,center,frame,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps\n";
  std::string gps = "utc,prn,block,frame,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps\n";
  std::string lnss = "utc,satellite,frame,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps\n";
  std::string galileo = "utc,satellite,frame,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps\n";
  char buf[320];
  auto row = [&](std::string& dst, const std::string& head, const PosVel& pv) {
    std::snprintf(buf, sizeof buf, ",%.4f,%.4f,%.4f,%.7f,%.7f,%.7f\n", pv.position_m.x(),
                  pv.position_m.y(), pv.position_m.z(), pv.velocity_mps.x(), pv.velocity_mps.y(),
                  pv.velocity_mps.z());
    dst += head;
    dst += buf;
  };
  // Each LNSS trajectory is built once over the span, then sampled.
  std::vector<orbit::Trajectory> lnss_traj;
  for (const scene::LnssSatellite& o : s.lnss)
    lnss_traj.push_back(env.lnss(o.name).propagate(span.start, span.stop(), span.step));
  for (std::int64_t i = 0; i < grid.count; ++i) {
    const Epoch t = grid.at(i);
    const std::string utc = t.toIso8601(TimeScale::UTC, 3);
    row(bodies, utc + ",Sun,Earth,GCRF", env.bodyState(Body::Sun, Body::Earth, t));
    row(bodies, utc + ",Moon,Earth,GCRF", env.bodyState(Body::Moon, Body::Earth, t));
    // One ITRF -> GCRF transform per epoch, shared by all satellites.
    const FrameTransform itrf_to_gcrf = env.frames().transform(FrameId::ITRF, FrameId::GCRF, t);
    for (const gnss::GpsSatellite& g : env.gps()) {
      row(gps, utc + "," + g.id() + "," + std::string(gnss::toString(g.block)) + ",GCRF",
          itrf_to_gcrf.apply(env.gpsOrbits().stateEcef(g.prn, t)));
    }
    for (std::size_t k = 0; k < s.lnss.size(); ++k) {
      row(lnss, utc + "," + s.lnss[k].name + ",MoonInertial", lnss_traj[k].state(t));
    }
    for (const gnss::GpsSatellite& g : env.galileo())
      row(galileo, utc + "," + g.id() + ",GCRF", itrf_to_gcrf.apply(env.galileoOrbits()->stateEcef(g.prn, t)));
  }
  json summary;
  summary["scene"] = s.file.string();
  summary["start_utc"] = span.start.toIso8601(TimeScale::UTC, 3);
  summary["step_s"] = span.step.toSeconds();
  summary["duration_s"] = span.duration.toSeconds();
  summary["epochs"] = grid.count;
  summary["gps_satellites"] = env.gps().size();
  json blocks = json::object();
  for (const gnss::GpsSatellite& g : env.gps()) blocks[std::string(gnss::toString(g.block))] = blocks.value(std::string(gnss::toString(g.block)), 0) + 1;
  summary["gps_blocks"] = blocks;
  json sats = json::array();
  for (const gnss::GpsSatellite& g : env.gps()) sats.push_back({{"prn", g.id()}, {"svn", g.svn}, {"block", gnss::toString(g.block)}, {"name", g.name}});
  summary["gps"] = sats;
  json gal = json::array();
  for (const gnss::GpsSatellite& g : env.galileo()) gal.push_back({{"satellite", g.id()}, {"name", g.name}});
  summary["galileo_satellites"] = env.galileo().size();
  if (!env.galileo().empty()) summary["galileo"] = gal;
  json l = json::array();
  for (const auto& o : s.lnss) l.push_back(o.name);
  summary["lnss_satellites"] = l;
  summary["provenance"] = env.provenance();
  writeFileAtomically(out_dir / "bodies.csv", bodies);
  writeFileAtomically(out_dir / "gps.csv", gps);
  writeFileAtomically(out_dir / "lnss.csv", lnss);
  if (!env.galileo().empty()) writeFileAtomically(out_dir / "galileo.csv", galileo);
  writeFileAtomically(out_dir / "summary.json", summary.dump(2) + "\n");
  return summary;
}

nlohmann::json writeOrbits(const Environment& env, const std::vector<std::string>& names, const RunSpan& span,
                           const Duration& step, TimeScale ts, const std::filesystem::path& oem_path, const Epoch& creation,
                           const OemOutput& output) {
  if (output.version != "2.0" && output.version != "3.0")
    throw UsageError("--oem-version: expected 2 or 3, got '" + output.version + "'");
  const scene::SceneSettings& s = env.scene();
  if (names.empty()) throw InputError(s.file.string(), 0, "lnss", "at least one [[lnss]] satellite");
  std::vector<orbit::OemSegment> segments;
  json summary;
  summary["scene"] = s.file.string();
  summary["oem"] = oem_path.string();
  summary["start_utc"] = span.start.toIso8601(TimeScale::UTC, 3);
  summary["duration_s"] = span.duration.toSeconds();
  summary["step_s"] = step.toSeconds();
  summary["oem_version"] = output.version;
  summary["oem_format"] = output.format == orbit::OemFormat::Xml ? "xml" : "kvn";
  json sats = json::array();
  for (const std::string& name : names) {
    const LnssOrbit& lo = env.lnss(name);
    const orbit::Trajectory traj = lo.propagate(span.start, span.stop(), step);
    double rmin = 1e300, rmax = 0.0;
    for (const auto& n : traj.nodes()) {
      rmin = std::min(rmin, n.pv.position_m.norm());
      rmax = std::max(rmax, n.pv.position_m.norm());
    }
    sats.push_back({{"name", name}, {"model", lo.model()}, {"samples", traj.size()},
                    {"min_radius_km", rmin / 1e3}, {"max_radius_km", rmax / 1e3},
                    {"min_altitude_km", (rmin - constants::kMoonMeanRadius_m) / 1e3},
                    {"max_altitude_km", (rmax - constants::kMoonMeanRadius_m) / 1e3}});
    segments.push_back(orbit::oemSegmentFrom(traj, {name, "LNSS-" + name}, ts));
    segments.back().metadata.comments.push_back("Propagated by lnss: " + lo.model());
  }
  summary["satellites"] = sats;
  summary["provenance"] = env.provenance();
  std::vector<std::string> comments{"Scene: " + s.file.string(), "Ephemeris: " + std::string(env.ephemeris().name())};
  orbit::OemFile oem = orbit::makeOem(std::move(segments), "lnss " LNSS_VERSION, creation, comments);
  oem.header.version = output.version;
  orbit::OemWriteOptions wo;
  wo.format = output.format;
  orbit::writeOem(oem_path.string(), oem, wo);
  return summary;
}

json checkSummary(const Environment& env, const BodyShapes& bodies) {
  const scene::SceneSettings& s = env.scene();
  json out;
  out["scene"] = s.file.string();
  out["valid"] = true;
  out["scenario"] = {{"name", s.scenario.name},
                     {"start_utc", s.scenario.start.toIso8601(TimeScale::UTC, 3)},
                     {"duration_s", s.scenario.duration.toSeconds()},
                     {"step_s", s.scenario.step.toSeconds()}};
  out["gps_satellites"] = env.gps().size();
  out["galileo_satellites"] = env.galileo().size();
  json l = json::array();
  for (const auto& o : s.lnss) l.push_back(o.name);
  out["lnss_satellites"] = l;
  out["provenance"] = env.provenance();
  out["provenance"]["shapes"] = bodies.provenance();
  return out;
}

}  // namespace lnss::pipeline
