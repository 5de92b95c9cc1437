// lnss/link/antenna.hpp — antenna gain patterns: G(off-boresight angle, azimuth) in dBi.
//
// Concept: one small interface for every pattern (the GPS transmit panels, the LNSS
// high-gain receive antenna, user tables), so the link budget never knows where a gain came
// from. Angles are in the antenna's own frame: off-boresight t in [0, pi] from the boresight
// (+z), azimuth phi about it from +x toward +y (for a GPS satellite: the yaw-steered body frame
// of lnss/link/attitude.hpp).
//
//   RingArrayPattern iir(params);                       // the fitted two-ring helix model
//   double g_dbi = iir.gain_dbi(15.0 * units::kDegree, 0.0);
//   auto user = readPatternFile("svn61_l1.csv");        // 1-D angle-gain table or 2-D grid
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace lnss::link {

class AntennaPattern {
 public:
  virtual ~AntennaPattern() = default;
  //! Gain toward (off_boresight_rad in [0, pi], any azimuth_rad) [dBi].
  virtual double gain_dbi(double off_boresight_rad, double azimuth_rad) const = 0;
  //! One line for provenance ("ring-array IIR", "table svn61.csv", ...).
  virtual std::string describe() const = 0;
};

/*! The physically shaped GPS L-band panel model: a 12-helix array (inner ring of 4, outer
 *  ring of 8 fed in antiphase to flatten the beam over the Earth), azimuth-averaged rings as
 *  Bessel J0 array factors, helix elements as cos^q plus a back-radiation floor:
 *    P(t) = |J0(2 pi a1 sin t) + w e^{j psi} J0(2 pi a2 sin t)|^2 (cos^q t [t < 90 deg] + b)
 *    G(t) = 10 log10(4 pi P(t) / integral P dOmega) - L.
 *  Parameters are fitted to published patterns by scripts/fixtures/fit_gps_tx_antenna.py. */
struct RingArrayParameters {
  double inner_ring_radius_wavelengths = 0.8;  //!< a1
  double outer_ring_radius_wavelengths = 2.4;  //!< a2
  double outer_ring_amplitude = 0.75;          //!< w
  double outer_ring_phase_rad = 2.2;           //!< psi
  double element_exponent = 8.0;               //!< q
  double back_floor_db = -18.0;                //!< b [dB relative to the element peak]
  double gain_correction_db = 1.4;             //!< L: directivity -> gain [dB]
  //! Throws InputError (file = where, field = the parameter) unless physically meaningful.
  void validate(const std::string& where) const;
};

class RingArrayPattern final : public AntennaPattern {
 public:
  explicit RingArrayPattern(const RingArrayParameters& p, std::string label = "ring-array");
  double gain_dbi(double off_boresight_rad, double azimuth_rad) const override;
  std::string describe() const override { return label_; }
  const RingArrayParameters& parameters() const { return p_; }

 private:
  RingArrayParameters p_;
  std::string label_;
  std::vector<double> table_dbi_;  //!< G on a 0.01 deg grid, 0..180 deg (linear interpolation)
};

//! A 1-D table G(t) (azimuth-independent), linear in dB between samples.
class TablePattern final : public AntennaPattern {
 public:
  TablePattern(std::vector<double> off_boresight_rad, std::vector<double> gain_dbi, std::string label);
  double gain_dbi(double off_boresight_rad, double azimuth_rad) const override;
  std::string describe() const override { return label_; }

 private:
  std::vector<double> t_rad_, g_dbi_;
  std::string label_;
};

//! A 2-D grid G(t, phi): rows t >= 0 increasing, columns phi uniformly spaced over 360 deg;
//! bilinear in dB, periodic in phi.
class GridPattern final : public AntennaPattern {
 public:
  GridPattern(std::vector<double> off_boresight_rad, std::vector<double> azimuth_rad,
              std::vector<double> gain_dbi_row_major, std::string label);
  double gain_dbi(double off_boresight_rad, double azimuth_rad) const override;
  std::string describe() const override { return label_; }

 private:
  std::vector<double> t_rad_, phi_rad_, g_dbi_;
  std::string label_;
};

/*! The LNSS high-gain receive antenna: a parabolic main lobe G0 - 12 (t / t3dB)^2 dB (t3dB
 *  the full 3 dB beamwidth; ITU-R S.1528-style reference main lobe) that stops at the
 *  side-lobe floor. Throws InputError (field) for a non-positive beamwidth or a floor above G0. */
class ParabolicBeamPattern final : public AntennaPattern {
 public:
  ParabolicBeamPattern(double boresight_gain_dbi, double beamwidth_3db_rad, double sidelobe_floor_dbi,
                       const std::string& where = "receiver");
  double gain_dbi(double off_boresight_rad, double azimuth_rad) const override;
  std::string describe() const override;

 private:
  double g0_dbi_, bw_rad_, floor_dbi_;
};

/*! Reads a pattern file (CSV, '#' comment lines, one header line):
 *   1-D: header `theta_deg,gain_dbi` (or `theta (deg),gain (dBi)`), rows t = 0 .. >= 90 deg;
 *   2-D: header `theta_deg,phi_0,phi_10,...` (phi in deg, uniform over 360), rows t (deg,
 *        rows with t < 0 are the same cut through boresight and are folded: G(-t, phi) =
 *        G(t, phi + 180) fills only what the t >= 0 rows leave empty).
 *  `offset_db` is added to every value (e.g. minus a gain correction factor for directivity
 *  files). Refuses, with file/line/column: gaps (missing cells, steps > 5 deg, not reaching
 *  90 deg), unsorted angles, non-numbers, NaN. */
std::unique_ptr<AntennaPattern> readPatternFile(const std::filesystem::path& path, double offset_db = 0.0);
std::unique_ptr<AntennaPattern> parsePattern(const std::string& text, const std::string& name, double offset_db = 0.0);

/*! The beam of a transmit pattern along azimuth 0 [deg off boresight]: the main lobe ends at
 *  the first null, the first side lobe at the second. A null is a local minimum of the gain at
 *  least 10 dB below the pattern's peak (the shallow dip near boresight that shapes the Earth
 *  coverage is not one). 0.1 deg scan to 90 deg; a pattern without nulls gives 0 (no lobe). */
struct BeamEdges {
  double main_lobe_deg = 0.0;
  double side_lobe_deg = 0.0;
};
BeamEdges beamEdges(const AntennaPattern& pattern);

}  // namespace lnss::link
