// Replaying a real day end to end through scenes and the CLI: the same GPS satellites from the
// RINEX broadcast file and from the IAC precise SP3 file of 2023-04-25 (../shared/reference,
// gps-orbits). Oracle: the SP3 precise orbit; the reference README measured 0.66-2.65 m between
// the two at 02:00 GPST (antenna phase centre vs centre of mass, plus broadcast error).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <sys/wait.h>

namespace fs = std::filesystem;

namespace {

std::string runOk(const std::string& args) {
  const std::string cmd = std::string(LNSS_CLI) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (p && fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = pclose(p);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << cmd << "\n" << out;
  return out;
}

fs::path writeScene(const fs::path& dir, const std::string& name, const std::string& source,
                    const fs::path& file) {
  const fs::path p = dir / (name + ".toml");
  std::ofstream(p) << "schema_version = 1\n[scenario]\nname = \"" << name
                   << "\"\nstart = \"2023-04-25T00:00:00 GPST\"\nduration_days = 1.0\nstep_s = 300.0\n"
                   << "[constellation]\nsource = \"" << source << "\"\nfile = \"" << file.string() << "\"\n";
  return p;
}

}  // namespace

TEST(ReplayRealDay, RinexBroadcastAgreesWithSp3ThroughTheCli) {
  const fs::path ref = fs::path(LNSS_SHARED_REFERENCE_DIR) / "gps-orbits";
  if (!fs::exists(ref / "IAC0MGXFIN_20231150000_01D_05M_ORB.SP3")) GTEST_SKIP() << "no ../shared/reference";
  const fs::path dir = fs::temp_directory_path() / "lnss_test_replay";
  fs::create_directories(dir);
  const fs::path rinex = writeScene(dir, "rinex", "rinex", ref / "BRDM00DLR_S_20231150000_01D_MN.rnx.gz");
  const fs::path sp3 = writeScene(dir, "sp3", "sp3", ref / "IAC0MGXFIN_20231150000_01D_05M_ORB.SP3");
  double worst_m = 0.0;
  for (const char* prn : {"G05", "G13", "G24", "G32"}) {
    SCOPED_TRACE(prn);
    const std::string q = std::string(" --satellite ") + prn +
                          " --center earth --frame ITRF --utc '2023-04-25T02:00:00 GPST'";
    const auto a = nlohmann::json::parse(runOk("ephemeris --scene " + rinex.string() + q));
    const auto b = nlohmann::json::parse(runOk("ephemeris --scene " + sp3.string() + q));
    double d2 = 0;
    for (int i = 0; i < 3; ++i) d2 += std::pow(a["position_m"][i].get<double>() - b["position_m"][i].get<double>(), 2);
    worst_m = std::max(worst_m, std::sqrt(d2));
    EXPECT_LT(std::sqrt(d2), 3.0);
  }
  RecordProperty("worst_broadcast_vs_sp3_m", std::to_string(worst_m));
}
