// lnss/visibility/visibility.hpp — from geometry to what a receiver at the LNSS tracks.
//
// Pipeline (DESIGN.md): for every epoch of the grid and every GPS satellite, the line of sight
// GPS antenna -> LNSS antenna (light time applied: the GPS state at transmission t_rx - range/c)
// is tested against the Earth and Moon (the Occluder of the scene's shapes) and against the GPS
// satellite's own bus (off-boresight > 90 deg leaves through the back of the Earth-deck panel);
// unblocked lines get their link budget (C/N0). A satellite is trackable while unblocked with
// C/N0 above the threshold; its trackable spans are found event-exactly (the 60 s scan brackets
// each transition, bisection narrows it to `refine_tolerance_s`), and the access intervals are
// the trackable spans lasting at least the minimum tracking duration (the paper's 40 s).
// Metrics follow on the grid (as the paper) and exactly from the intervals.
//
// The module knows no scene: its inputs are narrow providers (the GPS orbit provider, the
// ephemeris, the frame service, a Trajectory, a LinkBudget, an Occluder); lnss::pipeline
// builds them from a scene (pipeline::observe).
//
//   auto tables = std::make_shared<const SharedTables>(sources, start, stop);
//   VisibilityModel model(tables, lnss_trajectory, link_budget, settings);
//   Timeline tl = computeTimeline(model, occluder, step_s, duration_s);
//   tl.metrics.visible_ge1_percent ...
#pragma once

#include <array>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "lnss/core/huge_pages.hpp"
#include "lnss/core/interpolation.hpp"
#include "lnss/ephem/ephemeris.hpp"
#include "lnss/frames/frames.hpp"
#include "lnss/gnss/orbit_provider.hpp"
#include "lnss/gnss/satellite_catalog.hpp"
#include "lnss/ephem/body_state_table.hpp"
#include "lnss/frames/rotation_table.hpp"
#include "lnss/link/link_budget.hpp"
#include "lnss/orbit/trajectory.hpp"
#include "lnss/shapes/occluder.hpp"
#include "lnss/timing/schedule.hpp"
#include "lnss/visibility/interval_set.hpp"

namespace lnss::visibility {

struct VisibilitySettings {
  double refine_tolerance_s = 1e-3;  //!< event edges to 1 ms
  double power_offset_db = 0.0;      //!< added to every GPS transmit power (sensitivity)
  bool light_time = true;            //!< GPS state at transmission time
  double gps_node_step_s = 300.0;    //!< GPS state table spacing (cubic Hermite, < 0.3 m)
  void validate() const;             //!< throws InputError naming the field
};

//! Why a line of sight is not usable.
enum class Block : std::uint8_t { None = 0, Earth = 1, Moon = 2, GpsBody = 3 };
std::string_view toString(Block b);

//! One GPS -> LNSS line at one reception epoch.
struct LosSample {
  Block block = Block::None;
  double range_m = 0.0;            //!< GPS antenna at transmission -> LNSS at reception
  double range_rate_mps = 0.0;
  double tx_off_boresight_rad = 0.0, tx_azimuth_rad = 0.0, rx_off_boresight_rad = 0.0;  //!< azimuth, rx: 0 for GpsBody
  link::LinkTerms link{};
  Eigen::Vector3d gps_m = Eigen::Vector3d::Zero();   //!< GPS antenna at transmission, GCRF
  Eigen::Vector3d lnss_m = Eigen::Vector3d::Zero();  //!< LNSS antenna at reception, GCRF
  //! False for a line a bounding shell blocked (evaluateLinesShelled): no link budget computed.
  bool link_known = true;
  //! False when the bounding shells already decided the line: the occluder need not see it.
  bool needs_occluder = true;
};

/*! The GPS (and Galileo) states of every satellite on one uniform time grid, cubic Hermite
 *  between nodes (positions and velocities): the hot-loop table of the visibility kernel.
 *  Structure of arrays: node i holds x, y, z, vx, vy, vz, each for all satellites in a row, so
 *  that an epoch's satellites interpolate in one vectorised pass (time as double seconds from
 *  the run's origin, no Epoch arithmetic per call). */
class GpsStateTable {
 public:
  GpsStateTable() = default;
  //! nodes[k][i]: satellite k at t0_s + i step_s, i < node_count (>= 2) for every satellite
  //! (none at all is a table of no satellites).
  GpsStateTable(double t0_s, double step_s, std::size_t node_count, const std::vector<std::vector<PosVel>>& nodes);
  //! The node interval of t_s (clamped to the first / last interval).
  interp::GridPoint locate(double t_s) const { return interp::UniformGrid{t0_s_, h_s_, nodes_}.locate(t_s); }
  double step_s() const { return h_s_; }
  std::size_t satellites() const { return sats_; }
  //! Node i's 6 rows of satellites() values: x, y, z [m], vx, vy, vz [m/s], GCRF.
  const double* node(std::size_t i) const { return data_.data() + i * 6 * sats_; }
  PosVel at(std::size_t sat, double t_s) const;  //!< one satellite (the kernel's arithmetic)

 private:
  double t0_s_ = 0.0, h_s_ = 1.0;
  std::size_t sats_ = 0, nodes_ = 0;
  std::vector<double> data_;
};

//! What the shared tables are sampled from (references: used during construction only).
struct TableSources {
  const gnss::GpsOrbitProvider& gps_orbits;   //!< ECEF (ITRF) states by PRN
  std::vector<gnss::GpsSatellite> satellites; //!< GPS in PRN order, then Galileo in PRN order
  const Ephemeris& ephemeris;                 //!< geocentric Moon and Sun
  const FrameService& frames;                 //!< Earth and Moon attitudes
  FrameId earth_fixed = FrameId::ITRF;        //!< the Earth mesh's frame (must be ITRF)
  FrameId moon_fixed = FrameId::MoonME;       //!< the Moon mesh's frame
  const gnss::GpsOrbitProvider* galileo_orbits = nullptr;  //!< the Galileo satellites' states, if any
};

/*! What every LNSS orbit of a run shares, sampled once over [start, stop] (seconds from
 *  start): the GPS states (GCRF), the geocentric Moon and Sun, and the Earth and Moon attitudes
 *  (body-fixed -> GCRF). Immutable after construction; build it once and hand it to the
 *  VisibilityModel of each orbit. */
struct SharedTables {
  SharedTables(const TableSources& sources, const Epoch& start, const Epoch& stop, double gps_node_step_s = 300.0);
  Epoch start, stop;
  double gps_node_step_s;
  std::vector<gnss::GpsSatellite> sats;
  GpsStateTable gps;                     //!< GCRF, every satellite
  BodyStateTable moon, sun;              //!< geocentric, GCRF; CoverageError beyond start - 1 h (Sun 2 h), stop + 1 h (2 h)
  RotationTable earth_rot, moon_rot;     //!< body-fixed -> GCRF, from their own origin (start - 1 h)
  //! Body-fixed -> GCRF at start + t_s (the tables begin an hour before start).
  Eigen::Matrix3d earthRotation(double t_s) const { return earth_rot.rotation(t_s + kRotationLead_s); }
  Eigen::Matrix3d moonRotation(double t_s) const { return moon_rot.rotation(t_s + kRotationLead_s); }
  static constexpr double kRotationLead_s = 3600.0;

 private:
  struct Bodies;  // the Moon, Sun and attitude tables, built concurrently
  SharedTables(const TableSources& sources, const Epoch& start, const Epoch& stop, double gps_node_step_s, Bodies&& b);
};

/*! The narrow view of a line-of-sight model that the timeline stages need: lines and link
 *  budgets of every satellite at a time, and the receiver's tracking rule. VisibilityModel is
 *  the product's; tests drive the stages with analytic ones (no scene, no mesh). Evaluation
 *  must be const and thread-safe. */
class LineModel {
 public:
  virtual ~LineModel() = default;
  virtual std::size_t satelliteCount() const = 0;
  //! All satellites at origin + t_s without the Earth/Moon test; `poses` receives the body
  //! poses for the occluder and `out[k].block` is None or GpsBody.
  virtual void evaluateLines(double t_s, std::span<LosSample> out, shapes::EpochPoses& poses) const = 0;
  /*! As evaluateLines, with the occluder's bounding shells tested first (segment_clip.hpp): a
   *  line they block gets block Earth or Moon and no link budget (link_known false), one they
   *  clear keeps None with needs_occluder false. The default ignores the shells. */
  virtual void evaluateLinesShelled(double t_s, std::span<LosSample> out, shapes::EpochPoses& poses,
                                    const shapes::BoundingShells& /*shells*/) const {
    evaluateLines(t_s, out, poses);
  }
  //! One satellite, likewise.
  virtual LosSample evaluateLine(double t_s, std::size_t sat, shapes::EpochPoses& poses) const = 0;
  //! One satellite with the shells first, as evaluateLinesShelled; `poses` is filled when
  //! needs_occluder is true. The default ignores the shells.
  virtual LosSample evaluateLineShelled(double t_s, std::size_t sat, shapes::EpochPoses& poses,
                                        const shapes::BoundingShells& /*shells*/) const {
    return evaluateLine(t_s, sat, poses);
  }
  virtual double cn0ThresholdDbhz(std::size_t sat) const = 0;  //!< [dB-Hz] satellite `sat` trackable above it
  virtual double minTrackDuration_s() const = 0;   //!< [s] an access lasts at least this long
  virtual double refineTolerance_s() const = 0;    //!< [s] event edges to this width
  //! trackable = unblocked and C/N0 above the satellite's threshold.
  bool trackable(const LosSample& s, std::size_t sat) const {
    return s.block == Block::None && s.link.cn0_dbhz > cn0ThresholdDbhz(sat);
  }
};

//! One LNSS orbit's lines of sight: the shared tables, the LNSS trajectory, and the link
//! budget. Evaluation is const (thread-safe); the Occluder passed in carries the poses.
class VisibilityModel final : public LineModel {
 public:
  //! With the run's shared tables; [tables->start, tables->stop] is the run.
  VisibilityModel(std::shared_ptr<const SharedTables> tables, const orbit::Trajectory& lnss_mci,
                  const link::LinkBudget& link, VisibilitySettings settings = {});
  std::size_t satelliteCount() const override { return env_->sats.size(); }
  const std::vector<gnss::GpsSatellite>& satellites() const { return env_->sats; }
  const Epoch& origin() const { return env_->start; }
  const link::LinkBudget& link() const { return link_; }
  const VisibilitySettings& settings() const { return settings_; }
  //! All satellites at reception time origin + t_s, without the Earth/Moon test; `poses`
  //! receives the body poses for it and `out[k].block` is None or GpsBody (a GPS-bus line
  //! carries only its block and C/N0 -inf: evaluateLine gives the rest). Thread-safe.
  void evaluateLines(double t_s, std::span<LosSample> out, shapes::EpochPoses& poses) const override;
  void evaluateLinesShelled(double t_s, std::span<LosSample> out, shapes::EpochPoses& poses,
                            const shapes::BoundingShells& shells) const override;
  //! All satellites at reception time origin + t_s (poses the occluder once).
  void evaluate(double t_s, const shapes::Occluder& occ, std::span<LosSample> out) const;
  //! One satellite (poses the occluder).
  LosSample evaluateOne(double t_s, std::size_t sat, shapes::Occluder& occ) const;
  //! One satellite without the Earth/Moon test (block None or GpsBody) and its poses; thread-safe.
  LosSample evaluateLine(double t_s, std::size_t sat, shapes::EpochPoses& poses) const override;
  LosSample evaluateLineShelled(double t_s, std::size_t sat, shapes::EpochPoses& poses,
                                const shapes::BoundingShells& shells) const override;
  //! The receiver's threshold for the satellite's system (ReceiverSettings::thresholdFor).
  double cn0ThresholdDbhz(std::size_t sat) const override { return link_.receiver().thresholdFor(env_->sats[sat].system); }
  double minTrackDuration_s() const override { return link_.receiver().min_track_duration_s; }
  double refineTolerance_s() const override { return settings_.refine_tolerance_s; }
  PosVel lnssGcrf(double t_s) const;
  PosVel gpsGcrf(std::size_t sat, double t_s) const;

 private:
  shapes::EpochPoses poses(double t_s, const PosVel& lnss) const;
  //! One line by the batch's kernel (one lane): GpsBody lines keep range, rate and ends too.
  LosSample single(double t_s, std::size_t sat, const PosVel& lnss, const shapes::BoundingShells* shells) const;
  void batch(double t_s, std::span<LosSample> out, shapes::EpochPoses& poses, const shapes::BoundingShells* shells) const;
  //! A line's angles and link budget (range_m set).
  void setLink(LosSample& s, std::size_t sat, double tx_off_rad, double tx_az_rad, double rx_off_rad) const;
  Eigen::Vector3d sunAt(double t_s) const;
  std::shared_ptr<const SharedTables> env_;
  const orbit::Trajectory& lnss_;  //!< MoonInertial
  const link::LinkBudget& link_;
  VisibilitySettings settings_;
};

//! What an epoch without a visible satellite lacked.
enum class EmptyCause : std::uint8_t {
  None = 0,         //!< not empty
  Occulted = 1,     //!< some satellite had C/N0 above threshold but the Earth or Moon blocked it
  LinkLimited = 2,  //!< no satellite reached the threshold, blocked or not
  ShortTrack = 3,   //!< some satellite was trackable, but not for the minimum duration
};
std::string_view toString(EmptyCause c);

struct Metrics {
  // On the grid (as the paper: a grid epoch counts when >= k satellites are visible there;
  // an ECOP is a run of consecutive empty epochs, lasting run length x step).
  double visible_ge1_percent = 0, visible_ge4_percent = 0, max_ecop_s = 0, mean_visible = 0;
  int ecop_count = 0, max_visible = 0;
  // Exact, from the access intervals.
  double visible_ge1_percent_exact = 0, visible_ge4_percent_exact = 0, max_ecop_exact_s = 0,
         mean_ecop_exact_s = 0;
  int ecop_count_exact = 0;
  std::vector<int> ecop_histogram;  //!< exact ECOPs by duration: <5, 5-15, 15-30, 30-60, >=60 min
  int empty_epochs = 0, empty_occulted = 0, empty_link_limited = 0, empty_short_track = 0;
  int access_intervals = 0;
};

//! The metrics of one system's satellites alone (a run with GPS and Galileo has one per system).
struct SystemMetrics {
  gnss::GnssSystem system = gnss::GnssSystem::Gps;
  int satellites = 0;
  double cn0_threshold_dbhz = 0.0;
  Metrics metrics;
};

struct StageTimes {
  double tables_s = 0, geometry_s = 0, events_s = 0, metrics_s = 0;
};

struct Timeline {
  Epoch start;
  double step_s = 60.0;
  int epochs = 0;
  double duration_s = 0.0;
  std::vector<gnss::GpsSatellite> sats;
  //! What the schedule carries of one line, and the line's direction for the filter's
  //! correlated errors (96-byte rows: a 61-day run keeps ~1.4 M).
  struct RowTerms {
    double cn0_dbhz = 0.0, range_m = 0.0, range_rate_mps = 0.0;
    double tx_off_boresight_rad = 0.0, tx_azimuth_rad = 0.0, rx_off_boresight_rad = 0.0;
    double tx_gain_dbi = 0.0, rx_gain_dbi = 0.0;
    std::array<float, 3> los_unit{};  //!< LNSS -> GPS unit vector, GCRF
    //! [m] the Earth's Shapiro delay of the line (0.02-0.06 m; the Moon's adds < 1 mm and is
    //! left out: relativity/light_time.hpp)
    float shapiro_m = 0.0f;
  };
  struct Row {
    int epoch = 0;
    int sat = 0;
    bool visible = false;
    RowTerms los;  //!< of an unblocked line (Block::None)
  };
  //! On huge pages (core/huge_pages.hpp): a 61-day schedule is ~1.4 M rows, 134 MB. resize()
  //! leaves the new rows unwritten: the scan writes each of them in parallel right after.
  using Rows = std::vector<Row, HugePageBufferAllocator<Row>>;
  Rows rows;                             //!< unblocked (or trackable) lines, by epoch then PRN
  std::vector<IntervalSet> trackable;    //!< per satellite, event-exact, before the duration rule
  std::vector<IntervalSet> access;       //!< per satellite, >= min tracking duration
  std::vector<std::uint8_t> visible_count;  //!< per epoch
  std::vector<std::uint8_t> unblocked_count;
  std::vector<EmptyCause> cause;         //!< per epoch
  Metrics metrics;                       //!< all satellites together
  std::vector<SystemMetrics> by_system;  //!< per system when there is more than one, else empty
  StageTimes times;
  std::size_t lines_of_sight = 0;        //!< evaluated (grid + refinement)
};

//! DIR/intervals.csv, DIR/timeline.csv and (with_schedule) DIR/schedule.csv, streamed, each
//! through a temporary name and a rename (the summary: pipeline::writeObservation). DIR must exist.
void writeTimelineFiles(const Timeline& tl, const std::filesystem::path& dir, bool with_schedule);
/*! One schedule.csv row (the timing module's row type: the file's units and columns), each
 *  value quantized to its column's resolution (docs/schedule-format.md), so that writing it and
 *  reading it back is exact. */
timing::ScheduleRow scheduleRow(const Timeline& tl, const Timeline::Row& r);
//! round(v * 10^decimals) / 10^decimals: the double that prints as exactly that decimal.
double quantize(double v, int decimals);
//! Appends `v` rounded to `decimals` (0-9) digits after the point: the text of
//! std::to_chars(quantize(v, decimals), fixed, decimals), by integer arithmetic for
//! schedule-range values (how schedule.csv writes its columns).
void appendFixed(std::string& out, double v, int decimals);

/*! The timeline as one HDF5 file (`--format hdf5`): compound datasets /schedule (with_schedule:
 *  t_s, epoch, prn, block, system, visible and the link columns, the values schedule.csv
 *  holds), /intervals (prn, block, system, start_t_s, stop_t_s, duration_s) and /timeline (t_s,
 *  visible_count, unblocked_count, empty_cause); file attributes format (kHdf5Format),
 *  schedule_format, start_utc, step_s. Chunked; `compress`: shuffled and deflated (level 1).
 *  Written to a temporary name and renamed. InputError naming the file if it cannot be written. */
void writeTimelineHdf5(const Timeline& tl, const std::filesystem::path& file, bool with_schedule, bool compress = false);
inline constexpr const char* kHdf5Format = "lnss-observation-h5/1";

//! One access interval of one satellite (a row of intervals.csv), satellites in order, then time.
struct IntervalRow {
  int prn = 0;
  gnss::GpsBlock block = gnss::GpsBlock::IIR;
  gnss::GnssSystem system = gnss::GnssSystem::Gps;
  double start_t_s = 0.0, stop_t_s = 0.0, duration_s = 0.0;
};
std::vector<IntervalRow> intervalRows(const Timeline& tl);

std::string scheduleCsv(const Timeline& tl);
std::string intervalsCsv(const Timeline& tl);
std::string timelineCsv(const Timeline& tl);
//! The timeline's grid, metrics, counts and stage times (the core of every visibility summary).
nlohmann::json summaryJson(const Timeline& tl);
//! The schedule format written: /3 is /2 with the satellite's system as a last column; /2 is /1
//! with every t_s in fixed notation (never `1e+05`). The reader takes all three
//! (timing::parseSchedule).
inline constexpr const char* kScheduleFormat = "lnss-schedule/3";

//! Which lines of sight a Timeline keeps as rows: every unblocked one (schedule.csv), only
//! those trackable on the grid, the superset of the visible ones (a study's filter input), or
//! none (metrics, intervals and counts only: what a 1 s grid of 61 days can hold).
enum class TimelineRows { Unblocked, Trackable, None };

// ---- the timeline in stages ------------------------------------------------------------------
// 1. scanGrid: every grid epoch, all satellites: lines and link budgets in parallel, one
//    occlusion batch per chunk of epochs; what is trackable and above the threshold per epoch.
// 2. findEdges + refineEdges: every change of the trackable state between two grid epochs,
//    narrowed to the model's tolerance by root finding on C/N0 - threshold where the link
//    decides the edge, by bisection elsewhere (all edges step together, one occlusion batch
//    per step).
// 3. accessIntervals: the trackable spans per satellite from the edges, and the access intervals
//    (those lasting the minimum tracking duration).
// 4. computeMetrics: the visible flag of each row, counts per epoch, the causes of empty
//    epochs and the grid and exact metrics.

//! Stage 1's result: per epoch i and satellite k, index i * sats + k.
struct GridScan {
  std::size_t epochs = 0, sats = 0;
  double step_s = 60.0;
  //! Epochs x satellites flags: 0.3 GB each for a 1 s grid of 61 days, on huge pages (first
  //! touching them in 4 KiB pages cost more page faults than the scan's lines).
  using Flags = std::vector<std::uint8_t, HugePageAllocator<std::uint8_t>>;
  Flags trackable;  //!< unblocked and above the threshold
  //! Above the threshold and not through the GPS bus, at the epochs where no line is trackable
  //! (the causes of empty epochs need it only there: elsewhere a shell-blocked line reads 0).
  Flags above;
  std::vector<std::uint8_t> unblocked_count;  //!< per epoch
  Timeline::Rows rows;                        //!< as Timeline::rows (visible not yet set)
  //! The lines on either side of every change of a satellite's trackable state between grid
  //! epochs, by index i * sats + k: whether the engine found them unblocked, and their C/N0
  //! (the root finder's guide at the bracket ends, so that refinement need not recompute them).
  struct EdgeEnd {
    std::size_t index = 0;
    double cn0_dbhz = 0.0;
    bool unblocked = false;
  };
  std::vector<EdgeEnd> edge_ends;  //!< sorted by index
  std::size_t lines_of_sight = 0;
};
GridScan scanGrid(const LineModel& model, shapes::Occluder& occ, double step_s, std::size_t epochs, TimelineRows rows);

//! A change of one satellite's trackable state inside [lo_s, hi_s].
struct EdgeBracket {
  std::size_t sat = 0;
  double lo_s = 0.0, hi_s = 0.0;
  bool before = false;  //!< the state at lo_s (the state at hi_s is !before)
  //! The lines at lo_s and hi_s from the scan (GridScan::edge_ends), when it kept them.
  bool ends_known = false;
  double lo_cn0_dbhz = 0.0, hi_cn0_dbhz = 0.0;
  bool lo_unblocked = false, hi_unblocked = false;
  double edge_s() const { return 0.5 * (lo_s + hi_s); }
};
//! Every change between consecutive grid epochs, by satellite, then time.
std::vector<EdgeBracket> findEdges(const GridScan& scan);
//! How refineEdges narrows a bracket: root finding on C/N0 - threshold where the link decides
//! the edge (bisection elsewhere), or bisection throughout (the rule before issue 20).
enum class EdgeRefinement { RootFinding, Bisection };
/*! Narrows every bracket to at most the model's refine tolerance, always keeping the edge inside
 *  (each sample's trackable state decides which end it replaces; edge_s() is then within half
 *  the tolerance of it); returns the lines of sight evaluated. */
std::size_t refineEdges(const LineModel& model, shapes::Occluder& occ, std::vector<EdgeBracket>& edges,
                        EdgeRefinement method = EdgeRefinement::RootFinding);

//! Per satellite: the trackable spans on [0, (epochs - 1) step] from the refined edges, and the
//! access intervals among them (at least `min_track_s` long).
void accessIntervals(const GridScan& scan, const std::vector<EdgeBracket>& edges, double min_track_s,
                     std::vector<IntervalSet>& trackable, std::vector<IntervalSet>& access);

//! Stage 4 on a timeline whose rows, trackable and access sets are filled: sets rows[].visible,
//! visible_count, cause and metrics.
void computeMetrics(const GridScan& scan, Timeline& tl);

/*! The metrics of each system's satellites alone (Timeline::by_system), from a timeline whose
 *  metrics are computed and whose sats are set; `threshold_dbhz` per satellite. Empty for a
 *  timeline of one system. The causes of empty epochs are not split by system. */
std::vector<SystemMetrics> systemMetrics(const Timeline& tl, const std::vector<double>& threshold_dbhz);

//! All four stages on a grid [0, duration] every step (both ends included); start and sats are
//! left for the caller (computeTimeline fills them from a VisibilityModel).
Timeline assembleTimeline(const LineModel& model, shapes::Occluder& occ, double step_s, double duration_s,
                          TimelineRows rows = TimelineRows::Unblocked);

//! The timeline of a VisibilityModel: assembleTimeline with the model's origin and satellites.
Timeline computeTimeline(const VisibilityModel& model, shapes::Occluder& occ, double step_s, double duration_s,
                         TimelineRows rows = TimelineRows::Unblocked);

}  // namespace lnss::visibility
