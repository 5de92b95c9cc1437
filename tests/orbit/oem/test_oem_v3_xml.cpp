// OEM 3.0 (CCSDS 502.0-B-3) and the XML form (CCSDS 505.0-B), on files shaped as the standards'
// examples and as GMAT and Orekit write them (tests/data/oem/README.md says where each shape
// comes from). Oracles: the numbers typed in the fixtures (each read value is the correctly
// rounded SI double of its decimal text, so comparisons are exact against the same decimal
// shifted to metres); round trips are exact by construction of the writer.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <tuple>
#include <vector>

#include "lnss/core/error.hpp"
#include "lnss/orbit/oem.hpp"

using namespace lnss;
using namespace lnss::orbit;
namespace fs = std::filesystem;

namespace {
const fs::path kDir = fs::path(LNSS_TEST_DATA_DIR) / "oem";

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

std::string refused(const std::string& text, std::size_t* line = nullptr) {
  try {
    (void)parseOem(text, "bad.xml");
  } catch (const InputError& e) {
    if (line) *line = e.line();
    return e.field();
  }
  return "(accepted)";
}

void expectSameData(const OemFile& a, const OemFile& b) {
  ASSERT_EQ(a.segments.size(), b.segments.size());
  EXPECT_EQ(a.header.version, b.header.version);
  EXPECT_EQ(a.header.message_id, b.header.message_id);
  EXPECT_EQ(a.header.comments, b.header.comments);
  for (std::size_t s = 0; s < a.segments.size(); ++s) {
    const OemSegment& x = a.segments[s];
    const OemSegment& y = b.segments[s];
    EXPECT_EQ(x.metadata.object_name, y.metadata.object_name);
    EXPECT_EQ(x.metadata.user_defined, y.metadata.user_defined);
    EXPECT_EQ(x.data_comments, y.data_comments);
    ASSERT_EQ(x.lines.size(), y.lines.size());
    for (std::size_t i = 0; i < x.lines.size(); ++i) {
      EXPECT_EQ(x.lines[i].epoch, y.lines[i].epoch);
      EXPECT_EQ(x.lines[i].pv.position_m, y.lines[i].pv.position_m);
      EXPECT_EQ(x.lines[i].pv.velocity_mps, y.lines[i].pv.velocity_mps);
      EXPECT_EQ(x.lines[i].acceleration_mps2.has_value(), y.lines[i].acceleration_mps2.has_value());
      if (x.lines[i].acceleration_mps2) EXPECT_EQ(*x.lines[i].acceleration_mps2, *y.lines[i].acceleration_mps2);
    }
    ASSERT_EQ(x.covariances.size(), y.covariances.size());
    for (std::size_t c = 0; c < x.covariances.size(); ++c) {
      EXPECT_EQ(x.covariances[c].covariance_si, y.covariances[c].covariance_si);
      EXPECT_EQ(x.covariances[c].cov_ref_frame, y.covariances[c].cov_ref_frame);
    }
  }
}
}  // namespace

// The 502.0-B-3 example's shape: CLASSIFICATION and MESSAGE_ID in the header, accelerations on
// some lines and not others, a user-defined parameter. The trajectory leaves the accelerations
// out (they are not on every line) and interpolates the states.
TEST(Oem3, OptionalAccelerationsPerLineAndTheNewHeaderKeywords) {
  const OemFile f = readOem((kDir / "ccsds_v3_optional_accelerations.oem").string());
  EXPECT_EQ(f.header.version, "3.0");
  EXPECT_EQ(f.header.message_id, "OEM 202511041722");
  EXPECT_EQ(f.header.classification, "unclassified");
  ASSERT_EQ(f.segments.size(), 1u);
  const OemSegment& s = f.segments[0];
  ASSERT_EQ(s.lines.size(), 6u);
  int with_acc = 0;
  for (const OemDataLine& d : s.lines) with_acc += d.acceleration_mps2.has_value();
  EXPECT_EQ(with_acc, 3);
  EXPECT_EQ(s.lines[0].pv.position_m.x(), 2789619.0);  // 2789.619 km, read exactly
  EXPECT_EQ((*s.lines[0].acceleration_mps2).x(), -1.08);
  ASSERT_EQ(s.metadata.user_defined.size(), 1u);
  EXPECT_EQ(s.metadata.user_defined[0].first, "USER_DEFINED_SPACECRAFT");
  EXPECT_EQ(s.metadata.user_defined[0].second, "lunar relay pathfinder");
  const Trajectory t = s.trajectory();
  EXPECT_FALSE(t.hasAccelerations());
  EXPECT_EQ(t.frame(), FrameId::GCRF);
  // Written back: the same text in, the same text out, in 3.0 KVN and in XML.
  const std::string kvn = formatOem(f);
  EXPECT_NE(kvn.find("MESSAGE_ID = OEM 202511041722"), std::string::npos);
  expectSameData(f, parseOem(kvn, "again"));
  EXPECT_EQ(formatOem(parseOem(kvn, "again")), kvn);
  OemWriteOptions xml;
  xml.format = OemFormat::Xml;
  const std::string x = formatOem(f, xml);
  expectSameData(f, parseOem(x, "again.xml"));
  EXPECT_EQ(formatOem(parseOem(x, "again.xml"), xml), x);
  EXPECT_EQ(formatOem(parseOem(x, "again.xml")), kvn);  // XML -> KVN gives the KVN text
}

// The 502.0-B-2 example is Mars-centred: refused naming the file, the line and the keyword.
TEST(Oem3, TheStandardsMarsExampleIsRefusedNamingTheCentre) {
  try {
    (void)readOem((kDir / "ccsds_v2_mars_example.oem").string());
    FAIL() << "a Mars-centred OEM was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "CENTER_NAME");
    EXPECT_EQ(e.line(), 9u);
    EXPECT_NE(e.file().find("ccsds_v2_mars_example.oem"), std::string::npos);
  }
}

// GMAT's shape (OEM 1.0, aligned '=', CENTER_NAME = Luna, INTERPOLATION = Lagrange, lowercase
// exponents) and Orekit's (3.0, MESSAGE_ID, TDB, a covariance block) load into trajectories.
TEST(Oem3, FilesShapedAsGmatAndOrekitWriteThemLoad) {
  const OemFile g = readOem((kDir / "gmat_style.oem").string());
  EXPECT_EQ(g.header.version, "1.0");
  const Trajectory tg = g.segments.at(0).trajectory();
  EXPECT_EQ(tg.frame(), FrameId::MoonInertial);
  EXPECT_EQ(tg.interpolation().method, InterpolationMethod::Lagrange);
  EXPECT_EQ(g.segments[0].lines[1].pv.velocity_mps.y(), 1576.183963453296);
  const OemFile o = readOem((kDir / "orekit_style.oem").string());
  EXPECT_EQ(o.header.version, "3.0");
  EXPECT_EQ(o.segments.at(0).metadata.time_system, TimeScale::TDB);
  ASSERT_EQ(o.segments[0].covariances.size(), 1u);
  EXPECT_EQ(o.segments[0].covariances[0].covariance_si(0, 0), 1.0);  // 1e-6 km^2 = 1 m^2
  EXPECT_EQ(o.segments[0].covariances[0].covariance_si(3, 3), 1e-4);
  (void)o.segments[0].trajectory();
  // Both write back and read again to the same data, KVN and XML.
  for (const OemFile* f : {&g, &o}) {
    OemWriteOptions xml;
    xml.format = OemFormat::Xml;
    expectSameData(*f, parseOem(formatOem(*f), "kvn"));
    expectSameData(*f, parseOem(formatOem(*f, xml), "xml"));
  }
}

// The 505.0-B example's shape: schema location, comments (with an entity), a state vector with
// accelerations, two without and without units attributes, a covariance matrix.
TEST(OemXml, TheStandardsExampleShapeReadsAndRoundTrips) {
  const OemFile f = readOem((kDir / "ccsds_v2_example.xml").string());
  EXPECT_EQ(f.header.version, "2.0");
  EXPECT_EQ(f.header.comments, std::vector<std::string>{"OEM WITH OPTIONAL ACCELERATIONS"});
  const OemSegment& s = f.segments.at(0);
  EXPECT_EQ(s.data_comments, std::vector<std::string>{"Produced by lnss & hand-edited"});
  ASSERT_EQ(s.lines.size(), 3u);
  EXPECT_EQ(s.lines[2].pv.position_m.z(), 2518315.011596541);
  EXPECT_TRUE(s.lines[0].acceleration_mps2.has_value());
  EXPECT_FALSE(s.lines[1].acceleration_mps2.has_value());
  ASSERT_EQ(s.covariances.size(), 1u);
  EXPECT_EQ(s.covariances[0].comments, std::vector<std::string>{"1 m, 1 mm/s"});
  EXPECT_EQ(s.covariances[0].covariance_si(4, 3), 1e-8);  // CY_DOT_X_DOT 1e-14 km^2/s^2
  EXPECT_EQ(s.covariances[0].covariance_si(3, 4), 1e-8);
  EXPECT_EQ(s.covariances[0].covariance_si(5, 2), 1e-4);  // CZ_DOT_Z 1e-10 km^2/s
  OemWriteOptions xml;
  xml.format = OemFormat::Xml;
  const std::string once = formatOem(f, xml);
  EXPECT_NE(once.find("&amp;"), std::string::npos);
  EXPECT_EQ(formatOem(parseOem(once, "again"), xml), once);
  expectSameData(f, parseOem(once, "again"));
}

// Malformed XML is refused naming the XML line and the element.
TEST(OemXml, MalformedXmlNamesTheLineAndTheElement) {
  const std::string base = slurp(kDir / "ccsds_v2_example.xml");
  auto edit = [&](const std::string& from, const std::string& to) {
    std::string t = base;
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return at == std::string::npos ? t : t.replace(at, from.size(), to);
  };
  auto lineOf = [&](const std::string& needle) {
    const auto at = base.find(needle);
    return static_cast<std::size_t>(std::count(base.begin(), base.begin() + static_cast<long>(at), '\n') + 1);
  };
  std::size_t line = 0;
  EXPECT_EQ(refused(edit("</X_DOT>", "</XDOT>"), &line), "XML");  // not well-formed
  EXPECT_EQ(line, lineOf("</X_DOT>"));
  EXPECT_EQ(refused(edit("<X units=\"km\">1323.948737050397</X>", "<X units=\"m\">1323.948737050397</X>"), &line), "X");
  EXPECT_EQ(line, lineOf("<X units=\"km\">1323.948737050397</X>"));
  EXPECT_EQ(refused(edit("<Y units=\"km\">-992.0277619970721</Y>", "<Q>-992.0277619970721</Q>"), &line), "Q");
  EXPECT_EQ(refused(edit("<OBJECT_ID>2025-001A</OBJECT_ID>", ""), &line), "OBJECT_ID");  // mandatory, named at </metadata>'s META_STOP
  EXPECT_EQ(refused(edit("<CENTER_NAME>MOON</CENTER_NAME>", "<CENTER_NAME>MARS</CENTER_NAME>"), &line), "CENTER_NAME");
  EXPECT_EQ(line, lineOf("<CENTER_NAME>MOON</CENTER_NAME>"));
  EXPECT_EQ(refused(edit("<EPOCH>2025-11-09T00:03:00</EPOCH>", "<EPOCH>2025-11-09T00:00:30</EPOCH>"), &line), "EPOCH");
  EXPECT_EQ(line, lineOf("<EPOCH>2025-11-09T00:03:00</EPOCH>") - 1);  // the <stateVector> line
  EXPECT_EQ(refused(edit("<CZ_DOT_Z_DOT units=\"km**2/s**2\">1.0e-12</CZ_DOT_Z_DOT>", ""), &line), "covarianceMatrix");
  EXPECT_EQ(refused(edit("id=\"CCSDS_OEM_VERS\"", "id=\"CCSDS_OPM_VERS\""), &line), "id");
  EXPECT_EQ(refused(edit("<oem ", "<opm ").replace(base.rfind("</oem>"), 6, "</opm>"), &line), "oem");
  EXPECT_EQ(refused(edit("<body>", "<body>stray text"), &line), "body");
  EXPECT_EQ(refused("<?xml version=\"1.0\"?>\n<!DOCTYPE oem SYSTEM \"http://example.org/x.dtd\">\n<oem/>"), "id");  // no DTD fetched
}

namespace {
nlohmann::json framesTimes() {
  std::ifstream f(kDir / "frames_times.json");
  return nlohmann::json::parse(f);
}

std::string oemWith(const std::string& time_system, const std::string& ref_frame, const std::vector<std::string>& lines,
                    const std::string& start, const std::string& stop) {
  std::string t = "CCSDS_OEM_VERS = 3.0\nCREATION_DATE = 2025-11-09T00:00:00\nORIGINATOR = T\nMETA_START\nOBJECT_NAME = S\n"
                  "OBJECT_ID = S\nCENTER_NAME = EARTH\nREF_FRAME = " + ref_frame + "\nTIME_SYSTEM = " + time_system +
                  "\nSTART_TIME = " + start + "\nSTOP_TIME = " + stop + "\nMETA_STOP\n";
  for (const std::string& l : lines) t += l + "\n";
  return t;
}

std::string km(double m) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", m / 1000.0);
  return b;
}
}  // namespace

// TIME_SYSTEM TCG and TCB: an epoch written as the coordinate time's reading is the instant
// ERFA gives (frames_times.json: erfa.tttcg, erfa.tdbtcb through pyerfa). Tolerance 5 ns: the
// 9-decimal text (0.5 ns) and the conversion's round-off (~1 ns); TDB is lnss's own model
// (eraDtdb at the geocentre, as the fixture). Written back, the text reads as the same instant.
TEST(OemTimeSystems, TcgAndTcbEpochsAreTheInstantsErfaGives) {
  const nlohmann::json j = framesTimes();
  for (const auto& t : j["times"]) {
    for (const auto& [ts, key, jd_key, scale] : {std::tuple{"TCG", "tcg", "tt_jd", TimeScale::TT}, std::tuple{"TCB", "tcb", "tdb_jd", TimeScale::TDB}}) {
      const std::string e = t[key];
      const OemFile f = parseOem(oemWith(ts, "GCRF", {e + " 7000 0 0 0 7 0"}, e, e), "t.oem");
      const Epoch got = f.segments[0].lines[0].epoch;
      const Jd2 want{t[jd_key][0].get<double>(), t[jd_key][1].get<double>()};
      EXPECT_NEAR((got - Epoch::fromJd2(want.jd1, want.jd2, scale)).toSeconds(), 0.0, 5e-9) << ts << " " << e;
      EXPECT_EQ(f.segments[0].metadata.coordinate_time, std::string(ts) == "TCG" ? CoordinateTime::TCG : CoordinateTime::TCB);
      const std::string back = formatOem(f);
      EXPECT_NE(back.find(std::string("TIME_SYSTEM = ") + ts), std::string::npos);
      EXPECT_NEAR((parseOem(back, "back").segments[0].lines[0].epoch - got).toSeconds(), 0.0, 1e-9) << ts;
    }
  }
  // UT1 needs the Earth's UT1 - UTC: refused, naming TIME_SYSTEM.
  try {
    (void)parseOem(oemWith("UT1", "GCRF", {"2025-11-09T00:00:00 7000 0 0 0 7 0"}, "2025-11-09T00:00:00", "2025-11-09T00:00:00"), "t.oem");
    FAIL() << "UT1 accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "TIME_SYSTEM");
    EXPECT_NE(std::string(e.what()).find("UT1-UTC"), std::string::npos) << e.what();
  }
}

// REF_FRAME EME2000 / MOD / TOD: the trajectory is the GCRS state ERFA's matrices give
// (frames_times.json: erfa.bp06 rb and rbp, erfa.pnm06a; x_frame = R x_GCRS). Tolerance 1e-6 m:
// the 17-digit km text (1e-9 m) and the matrix round-off (1e-16 of 7.6e6 m).
TEST(OemFrames, Eme2000ModAndTodRotateToGcrsAsErfaDoes) {
  const nlohmann::json j = framesTimes();
  for (const char* frame : {"EME2000", "MOD", "TOD"}) {
    std::vector<std::string> lines;
    for (const auto& e : j["frames"]) {
      const auto& p = e[frame]["position_m"];
      const auto& v = e[frame]["velocity_mps"];
      lines.push_back(e["tt"].get<std::string>() + " " + km(p[0]) + " " + km(p[1]) + " " + km(p[2]) + " " + km(v[0]) + " " + km(v[1]) +
                      " " + km(v[2]));
    }
    const OemFile f = parseOem(oemWith("TT", frame, lines, j["frames"][0]["tt"], j["frames"][1]["tt"]), "f.oem");
    EXPECT_EQ(f.segments[0].metadata.ref_frame, frame);
    const Trajectory t = f.segments[0].trajectory();
    EXPECT_EQ(t.frame(), FrameId::GCRF);
    for (std::size_t k = 0; k < 2; ++k) {
      const auto& e = j["frames"][k];
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(t.nodes()[k].pv.position_m[i], e["gcrs_position_m"][i].get<double>(), 1e-6) << frame << k << i;
        EXPECT_NEAR(t.nodes()[k].pv.velocity_mps[i], e["gcrs_velocity_mps"][i].get<double>(), 1e-9) << frame << k << i;
      }
    }
    // The file's own values are kept: written back, the same REF_FRAME and numbers.
    expectSameData(f, parseOem(formatOem(f), "back"));
  }
}

// COV_REF_FRAME RTN and TNW: oracle by geometry. On the state r = (7000, 0, 0) km, v = (0, 7.5, 0)
// km/s the radial, transverse and normal axes are x, y, z; a diagonal RTN covariance (1, 10,
// 100 m)^2 is diag(1, 100, 1e4) m^2 in GCRF. TNW on v = (0, 5.3, 5.3) km/s: T = (0, 1, 1)/sqrt2.
// EME2000 covariances are rotated by the frame bias like the states; ITRF ones are refused.
TEST(OemCovariance, RtnTnwAndInertialFramesConvert) {
  auto cov = [](const OemFile& f) { return f.segments[0].covarianceInTrajectoryAxes(0, f.segments[0].trajectory()); };
  auto oem = [](const std::string& vel, const std::string& cov_frame) {
    std::string t = oemWith("UTC", "GCRF",
                            {"2025-11-09T00:00:00 7000 0 0 " + vel, "2025-11-09T00:01:00 6999 420 0 " + vel},
                            "2025-11-09T00:00:00", "2025-11-09T00:01:00");
    t += "COVARIANCE_START\nEPOCH = 2025-11-09T00:00:00\nCOV_REF_FRAME = " + cov_frame +
         "\n1e-6\n0 1e-4\n0 0 1e-2\n0 0 0 1e-8\n0 0 0 0 1e-8\n0 0 0 0 0 1e-8\nCOVARIANCE_STOP\n";
    return parseOem(t, "c.oem");
  };
  const Eigen::Matrix<double, 6, 6> rtn = cov(oem("0 7.5 0", "RTN"));
  EXPECT_NEAR(rtn(0, 0), 1.0, 1e-12);
  EXPECT_NEAR(rtn(1, 1), 100.0, 1e-10);
  EXPECT_NEAR(rtn(2, 2), 1e4, 1e-8);
  EXPECT_NEAR(rtn(0, 1), 0.0, 1e-10);
  const Eigen::Matrix<double, 6, 6> tnw = cov(oem("0 5.3 5.3", "TNW"));
  // sigma_T = 1 m along (0, 1, 1)/sqrt2, sigma_N = 10 m along W x T, sigma_W = 100 m along the
  // orbit normal r x v ~ (0, -1, 1)/sqrt2: the y-z block is (1 + 1e4)/2 on the diagonal.
  EXPECT_NEAR(tnw(0, 0), 100.0, 1e-8);
  EXPECT_NEAR(tnw(1, 1), 0.5 * (1.0 + 1e4), 1e-8);
  EXPECT_NEAR(tnw(1, 2), 0.5 * (1.0 - 1e4), 1e-8);
  const Eigen::Matrix<double, 6, 6> same = cov(oem("0 7.5 0", "GCRF"));
  EXPECT_EQ(same(1, 1), 100.0);
  const Eigen::Matrix<double, 6, 6> eme = cov(oem("0 7.5 0", "EME2000"));
  EXPECT_NEAR(eme(1, 1), 100.0, 1e-9 * 1e4);  // a 1e-7 rad rotation moves 1e-7 of the z variance
  EXPECT_GT(std::abs(eme(1, 2)), 0.0);
  EXPECT_THROW((void)cov(oem("0 7.5 0", "ITRF2000")), InputError);
}
