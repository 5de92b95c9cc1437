#include "lnss/time/time_scales.hpp"

#include <cmath>

namespace lnss::timescales {

namespace {
// L_G / (1 - L_G): TCG - TT per second of TT.
constexpr double kTcgMinusTtRate = kLG / (1.0 - kLG);
}  // namespace

double tcgMinusTt_s(const Epoch& t) {
  const Jd2 tt = t.toJd2(TimeScale::TT);
  // (jd1 - T0) is exact in double for any modern jd1; jd2 added after.
  return kTcgMinusTtRate * ((tt.jd1 - kT0JdTT) + tt.jd2) * units::kDay;
}

Jd2 toTcgJd2(const Epoch& t) {
  const Jd2 tt = t.toJd2(TimeScale::TT);
  return {tt.jd1, tt.jd2 + tcgMinusTt_s(t) / units::kDay};
}

Epoch fromTcgJd2(const Jd2& tcg) {
  // TCG - T0 = (TT - T0) / (1 - L_G)  =>  TT = TCG - L_G (TCG - T0) (IAU 2000 B1.9).
  const double days_since_t0 = (tcg.jd1 - kT0JdTT) + tcg.jd2;
  return Epoch::fromJd2(tcg.jd1, tcg.jd2 - kLG * days_since_t0, TimeScale::TT);
}

double tcbMinusTdb_s(const Epoch& t) {
  // TCB = TDB - TDB0 + L_B/(1 - L_B) ((JD_TDB - T0) 86400 - TDB0) (eraTdbtcb's form).
  const Jd2 tdb = t.toJd2(TimeScale::TDB);
  return -kTdb0_s + kLB / (1.0 - kLB) * (((tdb.jd1 - kT0JdTT) + tdb.jd2) * units::kDay - kTdb0_s);
}

Jd2 toTcbJd2(const Epoch& t) {
  const Jd2 tdb = t.toJd2(TimeScale::TDB);
  return {tdb.jd1, tdb.jd2 + tcbMinusTdb_s(t) / units::kDay};
}

Epoch fromTcbJd2(const Jd2& tcb) {
  // TDB = TCB - L_B (JD_TCB - T0) 86400 + TDB0 (IAU 2006 Resolution B3).
  const double days_since_t0 = (tcb.jd1 - kT0JdTT) + tcb.jd2;
  return Epoch::fromJd2(tcb.jd1, tcb.jd2 - kLB * days_since_t0 + kTdb0_s / units::kDay, TimeScale::TDB);
}

}  // namespace lnss::timescales
