#include "lnss/visibility/interval_set.hpp"

#include <algorithm>
#include <utility>

namespace lnss::visibility {

IntervalSet::IntervalSet(std::vector<Interval> in) {
  std::sort(in.begin(), in.end(), [](const Interval& a, const Interval& b) { return a.start_s < b.start_s; });
  for (const Interval& i : in) {
    if (!(i.stop_s > i.start_s)) continue;
    if (!v_.empty() && i.start_s <= v_.back().stop_s) v_.back().stop_s = std::max(v_.back().stop_s, i.stop_s);
    else v_.push_back(i);
  }
}

double IntervalSet::totalDuration_s() const {
  double s = 0.0;
  for (const Interval& i : v_) s += i.duration_s();
  return s;
}

bool IntervalSet::contains(double t) const {
  auto it = std::upper_bound(v_.begin(), v_.end(), t, [](double x, const Interval& i) { return x < i.start_s; });
  if (it == v_.begin()) return false;
  --it;
  return t <= it->stop_s;
}

IntervalSet IntervalSet::unite(const IntervalSet& o) const {
  std::vector<Interval> all = v_;
  all.insert(all.end(), o.v_.begin(), o.v_.end());
  return IntervalSet(std::move(all));
}

IntervalSet IntervalSet::intersect(const IntervalSet& o) const {
  std::vector<Interval> out;
  std::size_t i = 0, j = 0;
  while (i < v_.size() && j < o.v_.size()) {
    const double a = std::max(v_[i].start_s, o.v_[j].start_s), b = std::min(v_[i].stop_s, o.v_[j].stop_s);
    if (b > a) out.push_back({a, b});
    (v_[i].stop_s < o.v_[j].stop_s) ? ++i : ++j;
  }
  return IntervalSet(std::move(out));
}

IntervalSet IntervalSet::complement(double t0, double t1) const {
  std::vector<Interval> out;
  double cursor = t0;
  for (const Interval& i : v_) {
    if (i.stop_s <= t0) continue;
    if (i.start_s >= t1) break;
    if (i.start_s > cursor) out.push_back({cursor, i.start_s});
    cursor = std::max(cursor, i.stop_s);
  }
  if (cursor < t1) out.push_back({cursor, t1});
  return IntervalSet(std::move(out));
}

IntervalSet IntervalSet::withMinDuration(double min_s) const {
  IntervalSet r;
  for (const Interval& i : v_)
    if (i.duration_s() >= min_s) r.v_.push_back(i);
  return r;
}

IntervalSet IntervalSet::atLeast(const std::vector<IntervalSet>& sets, int k) {
  std::vector<std::pair<double, int>> edges;
  for (const IntervalSet& s : sets)
    for (const Interval& i : s.v_) {
      edges.emplace_back(i.start_s, +1);
      edges.emplace_back(i.stop_s, -1);
    }
  // Stops before starts at equal times: touching intervals of different sets do not overlap.
  std::sort(edges.begin(), edges.end(), [](const auto& a, const auto& b) {
    return a.first < b.first || (a.first == b.first && a.second < b.second);
  });
  std::vector<Interval> out;
  int count = 0;
  double open = 0.0;
  for (const auto& [t, d] : edges) {
    const int before = count;
    count += d;
    if (before < k && count >= k) open = t;
    if (before >= k && count < k) out.push_back({open, t});
  }
  return IntervalSet(std::move(out));
}

}  // namespace lnss::visibility
