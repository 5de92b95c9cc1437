// lnss/navigation/nav_run.hpp — simulated orbit determination runs: the true LNSS orbit and
// clock, the signals the visibility stage found trackable, simulated measurements, the
// navigation filter over them, and its errors.
//
// Concept: a NavPlan is the navigation counterpart of timing::TrackingPlan: per grid step the
// true LNSS state (MoonInertial), the Earth's direction, and every visible signal with its
// transmitter's state at transmission (MoonInertial), C/N0, PRN and system. runNavigation draws
// the truth's clock (timing/truth.hpp), the initial estimate from N(truth, P0), and each
// measurement: pseudorange = |g - r| + bias + broadcast error (Gauss-Markov per satellite,
// timing/error_model.hpp; Galileo + the GGTO residual) + thermal noise (DLL from C/N0,
// timing/measurement.hpp), range rate = u . (v_g - v) + drift + FLL noise + the white
// signal-in-space rate error. Relativity is simulated and modelled alike (the timing filter's
// `realistic` handling): its terms cancel exactly and are left out of both. The filter
// (nav_filter.hpp) runs at every step, updating every m-th one.
//
//   NavPlan plan = ...;                          // pipeline::navigationPlanOf(...)
//   NavSettings ns;                              // documented defaults
//   NavRunResult r = runNavigation(plan, dyn, ns, 1);
//   NavMonteCarlo mc = navigationMonteCarlo(plan, dyn, ns, 1, 50);
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "lnss/frames/frames.hpp"
#include "lnss/gnss/gnss_system.hpp"
#include "lnss/navigation/nav_filter.hpp"
#include "lnss/time/epoch.hpp"
#include "lnss/timing/measurement.hpp"
#include "lnss/timing/truth.hpp"

namespace lnss::navigation {

//! One visible signal at a step.
struct NavLine {
  Eigen::Vector3d transmitter_m;    //!< at transmission, MoonInertial
  Eigen::Vector3d transmitter_mps;
  double cn0_dbhz = 0.0;
  std::uint8_t prn = 0;
  gnss::GnssSystem system = gnss::GnssSystem::Gps;
};

struct NavPlan {
  Epoch start;                        //!< t = 0
  double t0_s = 0.0;                  //!< t = 0 in seconds from the dynamics' reference epoch
  double step_s = 60.0;
  std::size_t n_steps = 0;            //!< grid epochs 0..n_steps
  std::vector<PosVel> truth;          //!< true LNSS state per epoch, MoonInertial
  std::vector<Eigen::Vector3d> earth_direction;  //!< unit LNSS -> Earth per epoch
  std::vector<std::size_t> offsets;   //!< size n_steps + 2; lines of epoch k: [offsets[k], offsets[k+1])
  std::vector<NavLine> lines;
  std::size_t visibleAt(std::size_t k) const { return offsets[k + 1] - offsets[k]; }
};

/*! A timing error model as the navigation filter sees it: the LNSS position is estimated, not
 *  an error source (lnss_position off); relativity, simulated and modelled alike, cancels and is
 *  left out of both (relativity NotSimulated). Everything else is kept. */
timing::ErrorModel navigationErrorModel(timing::ErrorModel e);

//! The default LNSS clock of a navigation run: CSAC, the SmallSat clock of the paper's five.
inline timing::ClockModel defaultNavigationClock() noexcept { return timing::builtinClock("CSAC"); }

struct NavSettings {
  int m = 1;                                  //!< update every m-th step
  timing::MeasurementSettings measurement{};  //!< noise and error model (ephemeris errors unused: estimated here)
  timing::ClockModel clock = defaultNavigationClock();  //!< the true clock and the filter's model
  timing::TruthModel truth = timing::TruthModel::Stochastic;  //!< the clock the filter's Q describes
  // Initial errors (the convergence case): 1 km, 1 m/s, 1 us, 1e-10 fractional frequency.
  double initial_position_sigma_m = 1000.0;
  double initial_velocity_sigma_mps = 1.0;
  double initial_bias_sigma_m = 299.792458;
  double initial_drift_sigma_mps = 0.0299792458;
  //! [s] errors before this are the convergence; the RMS and percentiles are over the rest.
  double settle_s = 86400.0;
  bool record_timeseries = true;
  /*! Divergence: a step whose position error exceeds this many sigma of its own covariance
   *  (NEES of the 8 states above nees_limit) for diverge_steps consecutive steps stops the run
   *  with a NumericalError naming the epoch. */
  double nees_limit = 1e3;
  int diverge_steps = 60;
  void validate() const;  //!< InputError naming every bad field
};

struct NavSeries {
  std::vector<double> t_s;
  std::vector<std::array<double, 3>> position_error_m;  //!< estimate - truth, MoonInertial
  std::vector<double> position_3sigma_m;                //!< 3 sqrt(trace P_rr)
  std::vector<double> velocity_error_mps, velocity_3sigma_mps;  //!< norms
  std::vector<double> bias_error_m, bias_3sigma_m;
  std::vector<double> along_earth_m;                    //!< position error along the Earth direction
  std::vector<double> nees;
  std::vector<int> measurements;
  //! The solution: the estimated position and velocity [m, m/s] (MoonInertial, plan.start + t_s)
  //! and their 6 x 6 covariance, lower triangle row by row (the OEM's order) [m^2, m^2/s, m^2/s^2].
  std::vector<std::array<double, 6>> estimate_rv;
  std::vector<std::array<double, 21>> covariance_rv;
};

struct NavRunResult {
  std::uint64_t seed = 0;
  double rms_position_m = 0, rms_velocity_mps = 0, rms_clock_bias_m = 0;  //!< after settle_s
  double rms_along_earth_m = 0, rms_across_earth_m = 0;
  double position_p68_m = 0, position_p95_m = 0, position_p997_m = 0;
  double mean_nees = 0;     //!< of the 8 states, after settle_s (8 for a consistent filter)
  double mean_nis = 0;      //!< per degree of freedom (1 for a consistent filter)
  std::size_t updates = 0, measurements = 0;
  NavSeries series;
};

/*! One run: the truth of seed `seed`, the filter from N(truth, P0). Throws NumericalError
 *  naming the epoch when the filter diverges (NavSettings) or its covariance breaks. */
NavRunResult runNavigation(const NavPlan& plan, const NavDynamics& dyn, const NavSettings& s, std::uint64_t seed);

struct NavMonteCarlo {
  std::vector<NavRunResult> runs;  //!< seeds seed .. seed + runs - 1 (series in the first only)
  double rms_position_m = 0, rms_velocity_mps = 0, rms_clock_bias_m = 0, rms_along_earth_m = 0,
         rms_across_earth_m = 0;  //!< over all runs (the root of the runs' mean squares)
  double position_p68_m = 0, position_p95_m = 0, position_p997_m = 0;  //!< the median over runs of each run's percentile
  double mean_nees = 0, mean_nis = 0;  //!< the mean over runs
};
//! Runs in parallel (TBB); the figures pool the errors of every run.
NavMonteCarlo navigationMonteCarlo(const NavPlan& plan, const NavDynamics& dyn, const NavSettings& s, std::uint64_t seed,
                                   int runs);

/*! The filter model's error along the true orbit: a_truth - a_filter at every epoch, a_truth the
 *  five-point second difference of the true positions (error h^4/90 |d6r/dt6| ~ h^4 n^4 |a| / 90:
 *  2e-7 m/s^2 at 60 s in a 100 km lunar orbit, against the 1e-5..1e-3 m/s^2 that a truncated
 *  lunar field leaves out there). Returns the RMS per axis, its 1/e correlation time and the spectral
 *  density q = 2 sigma^2 tau of the white noise that matches a Gauss-Markov process of that
 *  sigma and tau at low frequency: the default process noise of the navigation filter. */
struct ModelMismatch {
  double sigma_mps2 = 0, tau_s = 0, q_m2ps3 = 0;
};
ModelMismatch modelMismatch(const NavPlan& plan, const orbit::ForceModel& filter_model);

}  // namespace lnss::navigation
