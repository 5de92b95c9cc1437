// nrho_csv OUT_DIR — designs the paper's NRHO (default NrhoSettings, ErfaEphemeris) and writes
// OUT_DIR/nrho_mci.csv and OUT_DIR/nrho_rot.csv: t_days (since the study start), x_km,
// y_km, z_km, vx_kmps, vy_kmps, vz_kmps every 10 minutes over the 61 days, in MoonInertial
// and EarthMoonRotating. Input for scripts/plot_nrho.sh.
#include <cstdio>
#include <exception>
#include <string>

#include "lnss/core/units.hpp"
#include "lnss/ephem/central_bodies.hpp"
#include "lnss/orbit/nrho.hpp"

using namespace lnss;
using namespace lnss::orbit;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: nrho_csv OUT_DIR\n");
    return 2;
  }
  try {
    const NrhoSettings s;
    const ErfaEphemeris eph;
    const NrhoSolution sol = designNrho(s, eph);
    const auto model = makeNrhoForceModel(s, eph);
    std::vector<Epoch> at;
    for (double m = 0.0; m <= s.span.toSeconds() / units::kMinute; m += 10.0) {
      at.push_back(s.start + Duration::minutes(m));
    }
    const std::vector<StateVector> mci = sampleNrho(sol, *model, at);
    const EphemerisBodyStates bodies(eph);
    const FrameService frames(bodies);
    const std::string dir = argv[1];
    std::FILE* fi = std::fopen((dir + "/nrho_mci.csv").c_str(), "w");
    std::FILE* fr = std::fopen((dir + "/nrho_rot.csv").c_str(), "w");
    if (!fi || !fr) {
      std::fprintf(stderr, "nrho_csv: cannot write to %s\n", dir.c_str());
      return 1;
    }
    const double km = units::kKilometre;
    for (std::FILE* f : {fi, fr}) std::fprintf(f, "t_days,x_km,y_km,z_km,vx_kmps,vy_kmps,vz_kmps\n");
    for (const StateVector& x : mci) {
      const double d = (x.epoch - s.start).toSeconds() / units::kDay;
      const StateVector r = frames.convert(x, FrameId::EarthMoonRotating);
      for (auto [f, v] : {std::pair{fi, &x}, std::pair{fr, &r}}) {
        const Eigen::Vector3d p = v->pv.position_m / km, w = v->pv.velocity_mps / km;
        std::fprintf(f, "%.6f,%.3f,%.3f,%.3f,%.6f,%.6f,%.6f\n", d, p.x(), p.y(), p.z(), w.x(), w.y(), w.z());
      }
    }
    std::fclose(fi);
    std::fclose(fr);
    std::printf("wrote %s/nrho_mci.csv and %s/nrho_rot.csv (%zu rows each)\n", dir.c_str(),
                dir.c_str(), mci.size());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "nrho_csv: %s\n", e.what());
    return 1;
  }
  return 0;
}
