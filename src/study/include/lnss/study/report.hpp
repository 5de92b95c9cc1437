// lnss/study/report.hpp — what a reader of the paper wants to look at: tables beside the
// paper's, gnuplot figures, and one HTML page that needs no network.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "lnss/navigation/nav_run.hpp"
#include "lnss/pipeline/coverage.hpp"
#include "lnss/visibility/visibility.hpp"

namespace lnss::study {

//! Figure data into `dir`: visible_<orbit>.dat (every 5th epoch), visible_2d_<orbit>.dat (the
//! first two days, every epoch), ecop_<orbit>.dat (runs of empty epochs, start/stop days).
void writeVisibilityPlotData(const std::filesystem::path& dir, const std::string& orbit, const visibility::Timeline& tl);
//! navigation_<orbit>.dat (every 30th step): t_days, position error norm and its 3 sigma, the
//! along-Earth error, clock-bias error and 3 sigma [m]; the first line names the clock.
void writeNavigationPlotData(const std::filesystem::path& dir, const std::string& orbit, const std::string& clock,
                             const navigation::NavSeries& s);
/*! Maps of a coverage run's per-site metrics (>= 4 availability, mean and median PDOP, 95 %
 *  position error)
 *  into DIR/plots/coverage_<metric>.png with gnuplot: a south (or north) polar stereographic
 *  projection when every site lies poleward of 60 deg, else longitude-latitude. Returns the
 *  PNGs relative to DIR; Error when gnuplot fails. */
std::vector<std::string> coverageMaps(const std::filesystem::path& dir, const pipeline::CoverageResult& c);
//! Mean and spread over seeds of every (orbit, clock, m).
nlohmann::json aggregate(const nlohmann::json& cases);
//! The paper's tables (visibility; RMS timing errors at m = 5) with ours beside them, and
//! the lunar UERE for every m.
std::string tablesMarkdown(const nlohmann::json& results);
/*! Renders the figures with gnuplot (pngcairo) into DIR/plots/ from the data files the
 *  study wrote; returns their paths relative to DIR. Throws Error if gnuplot fails or is
 *  missing (Debian: gnuplot-nox). */
std::vector<std::string> makePlots(const std::filesystem::path& dir, const nlohmann::json& results);
//! DIR/report.html: scene parameters, tables, plots, renders (whatever exists in renders/).
std::string reportHtml(const std::filesystem::path& dir, const nlohmann::json& results,
                       const nlohmann::json& provenance, const std::vector<std::string>& plots);

//! The filter's first 6 h, its convergence, which the filter figures' drift panels leave out.
inline constexpr double kFilterConvergence_days = 0.25;
//! The drift panels' first time [days]: after the convergence when the span leaves at least as
//! long after it, else the whole span (-1: every point; a panel of no points fails gnuplot's
//! autoscale). The series' data file holds the drift blocks from then on (study.cpp writeSeries).
inline double filterFigureDriftFrom_days(double span_days) {
  return span_days >= 2.0 * kFilterConvergence_days ? kFilterConvergence_days : -1.0;
}

//! The paper's published figures (Bhamidipati, Mina & Gao, Tables 3 and 4), for comparison.
struct PaperVisibility {
  const char* orbit;
  double max_ecop_s, ge1_percent, ge4_percent;
};
inline constexpr PaperVisibility kPaperVisibility[] = {
    {"ELFO", 3360, 99.2, 92.1}, {"NRHO", 420, 99.9, 92.9}, {"LLO", 2880, 61.5, 55.6}, {"PCO", 3900, 98.1, 90.8}};
struct PaperTiming {
  const char* clock;
  double bias_us[4];        //!< ELFO, NRHO, LLO, PCO at m = 5
  double drift_ns_per_s[4];
};
inline constexpr PaperTiming kPaperTiming[] = {
    {"CSAC", {0.0405, 0.0383, 0.0679, 0.0408}, {0.0407, 0.0401, 0.0419, 0.0404}},
    {"MAC", {0.0213, 0.0215, 0.0278, 0.0217}, {0.0081, 0.0081, 0.0081, 0.0083}},
    {"PRS-10", {0.0176, 0.0177, 0.0213, 0.0178}, {0.0045, 0.0046, 0.0045, 0.0046}},
    {"RAFS", {0.0123, 0.0121, 0.0143, 0.0121}, {0.0015, 0.0015, 0.0015, 0.0015}},
    {"DSAC", {0.0044, 0.0044, 0.0047, 0.0037}, {6.4347e-5, 6.5224e-5, 6.2655e-5, 5.6112e-5}}};
inline constexpr const char* kPaperOrbits[] = {"ELFO", "NRHO", "LLO", "PCO"};

}  // namespace lnss::study
