// lnss/time/utc_labels.hpp — the UTC labels of a regular grid of epochs, for output files.
//
// Why: a 1 s grid of 61 days has 5.3 M epochs, and converting each through the calendar
// (Epoch::toIso8601, ERFA) took longer than computing its lines of sight. Where the grid holds
// no leap second and its start and step are whole milliseconds, every label follows from the
// first by integer arithmetic on milliseconds and days (the civil-calendar day count of
// Hinnant's `days_from_civil`); elsewhere each epoch is converted. Both give the same text.
//
//   const UtcGridLabels utc(start, 60.0, n);
//   out += utc[i];   // "2025-11-09T00:01:00.000Z" (Epoch::toIso8601(UTC, 3) + "Z")
#pragma once

#include <cstddef>
#include <string_view>
#include <vector>

#include "lnss/time/epoch.hpp"

namespace lnss {

class UtcGridLabels {
 public:
  static constexpr std::size_t kWidth = 24;  //!< "YYYY-MM-DDThh:mm:ss.fffZ"
  //! The labels of start + i step_s, i = 0 .. n-1 (step_s > 0).
  UtcGridLabels(const Epoch& start, double step_s, std::size_t n);
  std::string_view operator[](std::size_t i) const { return {text_.data() + kWidth * i, kWidth}; }
  std::size_t size() const { return text_.size() / kWidth; }
  //! True when the labels were computed by arithmetic from the first (no leap second, whole ms).
  bool arithmetic() const { return arithmetic_; }

 private:
  std::vector<char> text_;
  bool arithmetic_ = false;
};

}  // namespace lnss
