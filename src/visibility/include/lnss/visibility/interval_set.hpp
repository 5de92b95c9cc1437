// lnss/visibility/interval_set.hpp — access as interval sets; outages as complements.
//
// Times are seconds since a run's origin epoch (double: sub-microsecond over decades of
// seconds). A set is kept normalised: sorted, disjoint, non-empty intervals; touching intervals
// are merged. Union, intersection, complement within a span and a minimum-duration filter are
// the whole algebra the visibility metrics need (Orekit / STK access semantics).
//
//   IntervalSet a({{0, 100}, {200, 300}}), b({{50, 250}});
//   IntervalSet both = a.intersect(b);              // {[50,100], [200,250]}
//   IntervalSet gaps = a.complement(0, 400);        // {[100,200], [300,400]}
//   IntervalSet tracked = a.withMinDuration(40.0);  // drops intervals shorter than 40 s
#pragma once

#include <vector>

namespace lnss::visibility {

struct Interval {
  double start_s = 0.0;
  double stop_s = 0.0;
  double duration_s() const { return stop_s - start_s; }
  bool operator==(const Interval&) const = default;
};

class IntervalSet {
 public:
  IntervalSet() = default;
  explicit IntervalSet(std::vector<Interval> intervals);  //!< normalises (sorts, merges, drops empty)
  const std::vector<Interval>& intervals() const { return v_; }
  bool empty() const { return v_.empty(); }
  std::size_t size() const { return v_.size(); }
  double totalDuration_s() const;
  bool contains(double t_s) const;  //!< closed intervals
  IntervalSet unite(const IntervalSet& o) const;
  IntervalSet intersect(const IntervalSet& o) const;
  //! [t0, t1] minus this set.
  IntervalSet complement(double t0_s, double t1_s) const;
  //! Only the intervals lasting at least `min_s`.
  IntervalSet withMinDuration(double min_s) const;
  //! Where at least k of the sets overlap (sweep over all edges).
  static IntervalSet atLeast(const std::vector<IntervalSet>& sets, int k);

 private:
  std::vector<Interval> v_;
};

}  // namespace lnss::visibility
