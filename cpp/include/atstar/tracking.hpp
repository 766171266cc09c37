#pragma once
/// \file tracking.hpp
/// Target tracking for the follower (ALGORITHM.md section 11): laser points
/// chained into clusters, and a constant-velocity Kalman filter whose
/// association a static obstacle cannot capture.
///
/// Points are (x, y) metres, packed as pairs in `const double*` arrays. Scan
/// points are in the robot frame (REP-103: x forward, y left) in beam order.
/// The filter lives in the odometry frame (the robot's dead-reckoned frame:
/// compass heading, translation from odometry), where a walking person moves
/// and a box does not.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace atstar {

/// Scan points chained into clusters. Cluster i holds points [start[i], stop[i]).
struct Clusters {
  std::vector<std::int64_t> start;
  std::vector<std::int64_t> stop;
  /// (x, y) of the body centre each cluster stands for, packed (2 per cluster).
  std::vector<double> centre;
  /// Distance (m) between a cluster's first and last point.
  std::vector<double> width;
  /// Bearing interval (radians) of its points seen from the robot's centre, packed (low, high).
  std::vector<double> span;
  /// At least half of its points lie within the gap of the `old` points: it was there before.
  std::vector<std::uint8_t> is_static;
  /// The points just before and after it are farther from the laser than its own ends (not a
  /// fragment seen past an edge).
  std::vector<std::uint8_t> foreground;
  /// At least half of its points lie within the gap of the `previous` points (the person's last step).
  std::vector<std::uint8_t> continues;

  std::size_t size() const { return start.size(); }
};

/// One laser's points within a step's points: they begin at index `begin` (and run to the next
/// segment's begin), cast from (`origin_x`, `origin_y`) in the robot frame (m).
struct ScanSegment {
  std::size_t begin = 0;
  double origin_x = 0.0, origin_y = 0.0;
};

/// Chain consecutive points (beam order) closer than `gap` (m) into clusters.
/// A cluster's centre is its centroid moved `2 / pi x body_radius` away from
/// the laser at (`origin_x`, `origin_y`) along the viewing ray (the visible
/// half of a disc seen from afar has its centroid that far in front of the
/// disc's centre). `old` (`old_count` points) are where obstacles were some
/// time ago and `previous` (`previous_count`) the points taken for the person
/// last step, both in this frame. Sums run as numpy's `add.reduceat` does, so
/// the centres equal atstar's former numpy code bit for bit.
/// \throws std::invalid_argument for a gap or body radius that is not finite and > 0.
Clusters cluster_points(const double* xy, std::size_t count, double gap, double body_radius, double origin_x,
                        double origin_y, const double* old, std::size_t old_count, const double* previous,
                        std::size_t previous_count);

/// The same for the points of several lasers one after the other: `segments` (`segment_count`,
/// begins increasing from 0) say where each laser's points begin and where it stands; points of
/// different lasers never chain, and a cluster's origin and neighbours are its own laser's.
/// \throws std::invalid_argument for segments that do not begin at 0 or do not increase, or
/// begin beyond the points, and as cluster_points.
Clusters cluster_segments(const double* xy, std::size_t count, double gap, double body_radius,
                          const ScanSegment* segments, std::size_t segment_count, const double* old,
                          std::size_t old_count, const double* previous, std::size_t previous_count);

/// The same, into `out` (its buffers keep their capacity between calls).
void cluster_segments_into(const double* xy, std::size_t count, double gap, double body_radius,
                           const ScanSegment* segments, std::size_t segment_count, const double* old,
                           std::size_t old_count, const double* previous, std::size_t previous_count, Clusters& out);

/// Parameters of the Tracker (the tracker's fields of atstar.FollowerConfig).
struct TrackerOptions {
  /// Points closer than this (m) chain into one cluster.
  double cluster_gap = 0.15;
  /// Radius (m) of the body a cluster stands for.
  double person_radius = 0.3;
  /// Clusters wider than this (m) are not a person.
  double person_max_width = 0.8;
  /// A detector's position is refined by the person-sized cluster within this (m).
  double detector_gate = 0.5;
  /// Association gate around the prediction: gate_min + gate_growth x (s since the last update), at most gate_max (m).
  double gate_min = 0.4;
  double gate_growth = 1.5;
  double gate_max = 3.0;
  /// Process noise of the constant-velocity model (m/s^2).
  double accel_noise = 1.0;
  /// Time constant (s) with which an unseen person's predicted speed fades.
  double coast_time = 2.0;
  /// The followed person's track unseen for longer than this (s) is dropped.
  double lost_timeout = 5.0;
  /// Everyone else's track: unseen for longer than this (s), a confirmed track is dropped (a tentative
  /// one after `tentative_timeout`).
  double people_timeout = 2.0;
  double tentative_timeout = 0.3;
  /// Two leg-like clusters (each at most leg_width wide) side by side in beam order, or with only the
  /// background seen between the legs in between (returns beyond the line through their centroids
  /// by more than leg_radius), their centroids at most leg_pair_distance apart, are one person's legs (m).
  double leg_width = 0.25;
  double leg_pair_distance = 0.55;
  /// A cluster at most legs_width wide in the foreground is a person's legs (one, or both seen as
  /// one): the body's centre is the legs' centre; wider ones, and ones partly hidden, are a body seen
  /// as a disc of person_radius (m).
  double legs_width = 0.40;
  /// Radius of a leg (m): a leg's centre lies 2 / pi x this behind its points' centroid.
  double leg_radius = 0.07;
  /// Mahalanobis gate of the association (chi-square, 2 degrees of freedom; 9.21: 99 %).
  double mahalanobis_gate = 9.21;
  /// A tentative track is confirmed once measured `confirm_hits` times where nothing stood
  /// static_after s before and `confirm_travel` m from where it was born, or by two detections that
  /// a laser cluster supports.
  int confirm_hits = 3;
  double confirm_travel = 0.5;
};

/// Throws std::invalid_argument naming the first field that is not finite and
/// > 0 (gate_growth: >= 0).
void check_tracker_options(const TrackerOptions& options);

/// What one Tracker::update returns when there is a followed track.
struct TrackEstimate {
  /// The person's position (m) and velocity over ground (m/s), robot frame.
  double x = 0.0, y = 0.0, vx = 0.0, vy = 0.0;
  /// A measurement (cluster, detector or camera bearing) this step.
  bool seen = false;
  /// Seconds since the last measurement.
  double age = 0.0;
  /// The scan points taken for the person: [first, last) (empty when none) but for [gap_first,
  /// gap_last) (empty when their legs are next to each other in beam order): the background seen
  /// between their legs.
  std::int64_t first = 0, last = 0, gap_first = 0, gap_last = 0;
  /// The followed track's id.
  std::int64_t id = -1;
};

/// One person's track (odometry frame inside the tracker; robot frame in `Tracker::people`).
struct Track {
  std::int64_t id = 0;
  /// Constant-velocity state (px, py, vx, vy) and its covariance (row-major 4 x 4).
  double x[4] = {0, 0, 0, 0};
  double p[4][4] = {};
  /// Seconds since the last measurement; measurements taken; where it was born (odometry frame).
  double age = 0.0;
  int hits = 0;
  /// Laser measurements where nothing stood static_after s before (a body moving through the open).
  int moving = 0;
  /// Laser measurements a detection agreed with.
  int detected = 0;
  /// The detector's recent calls of this track as the followed person (fading, see Tracker::update).
  double votes = 0.0;
  double birth[2] = {0, 0};
  bool confirmed = false;
  /// Measured this step.
  bool seen = false;
  /// Measured this step by a laser cluster where something already stood static_after s before.
  bool still = false;
  /// The scan points of its measurement this step: [first, last) (empty when none); of the followed
  /// person's, [gap_first, gap_last) are the background seen between their legs, not theirs.
  std::int64_t first = 0, last = 0, gap_first = 0, gap_last = 0;
};

/// One step's person candidate for the tracks of everyone but the followed person (odometry frame): a
/// person-sized cluster or leg pair the followed person left, or a detection no such cluster explains.
struct PersonCandidate {
  double x = 0.0, y = 0.0;
  /// The measurement's covariance (xx, xy, yy), m^2.
  double r00 = 0.0, r01 = 0.0, r11 = 0.0;
  /// Where something already stood static_after s before; in the foreground; seen by the detector;
  /// a laser cluster (not a detection alone).
  bool is_static = false, foreground = false, detected = false, laser = false;
  /// Its scan points [first, last) (laser candidates).
  std::int64_t first = 0, last = 0;
};

/// A track as `Tracker::people` reports it, in the robot frame now.
struct PersonEstimate {
  std::int64_t id = 0;
  double x = 0, y = 0, vx = 0, vy = 0;
  /// Position covariance (xx, xy, yy), m^2.
  double cxx = 0, cxy = 0, cyy = 0;
  bool confirmed = false, followed = false, seen = false, still = false;
  double age = 0.0;
  std::int64_t first = 0, last = 0;
};

/// Everyone's tracks: the followed person's (association of clusters, leg pairs, a detector's
/// position or a camera bearing, as `update` says) and everyone else's (person candidates from
/// leg-like clusters, leg pairs, body-sized clusters and detections; constant-velocity Kalman
/// filters; a Mahalanobis gate; one global assignment of the candidates the followed person left,
/// by the Hungarian method, per step; births, confirmation, coasting and deaths).
class Tracker {
 public:
  /// \throws as check_tracker_options.
  explicit Tracker(const TrackerOptions& options = TrackerOptions());

  /// Forget every track.
  void reset();

  /// One step. `xy` / `count`: this step's points (robot frame, each laser's
  /// in beam order, one laser after the other as `segments` say, see
  /// cluster_segments); `pose`: the robot's dead-reckoned (x, y, yaw) in the
  /// odometry frame; `dt`: seconds since the last step; `bearing`: a camera
  /// bearing to the followed person (radians, robot frame); `detection`: a
  /// detector's (x, y) of the followed person (robot frame); `others`: the
  /// detector's (x, y) of everyone else (`other_count` pairs, robot frame);
  /// `old`: the obstacle points of some time ago (robot frame).
  /// Returns the followed person's estimate, or nothing when there is none
  /// (never seen, or lost for longer than lost_timeout). Every track is in `people()`.
  std::optional<TrackEstimate> update(const double* xy, std::size_t count, const ScanSegment* segments,
                                      std::size_t segment_count, const double pose[3], double dt,
                                      std::optional<double> bearing, const double* detection, const double* old,
                                      std::size_t old_count, const double* others = nullptr,
                                      std::size_t other_count = 0);

  /// Follow the track `id` from now on (false: there is no such track).
  bool follow(std::int64_t id);
  /// Follow no one (every track is kept).
  void unfollow();

  bool has_track() const { return followed_ >= 0; }
  bool ever_seen() const { return ever_seen_; }
  /// The followed track's state (px, py, vx, vy), odometry frame, and its 4 x 4 covariance (row-major);
  /// zeros when there is none.
  const double* state() const;
  const double* covariance() const;
  /// The clusters of the last update.
  const Clusters& clusters() const { return clusters_; }
  /// Every track after the last update, robot frame (the followed one first when there is one).
  const std::vector<PersonEstimate>& people() const { return people_; }

 private:
  /// The step being taken: its points and lasers, the robot's pose (with its cosine and sine) and dt.
  struct Step {
    const double* xy = nullptr;
    std::size_t count = 0;
    const ScanSegment* segs = nullptr;
    std::size_t seg_count = 0;
    const double* pose = nullptr;
    double c = 1.0, s = 0.0, dt = 0.1;
    /// A robot-frame point in the odometry frame.
    double odom_x(double x, double y) const { return pose[0] + (c * x - s * y); }
    double odom_y(double x, double y) const { return pose[1] + (s * x + c * y); }
  };
  /// What the followed person's association did: measured them; a detection of them it refused.
  struct Followed {
    bool seen = false;
    const double* rejected = nullptr;
  };

  // The stages of update, in order.
  void describe_clusters();
  Followed associate_followed(std::optional<double> bearing, const double* detection, bool was_seen);
  void gather_candidates(const double* rejected, const double* target, const double* others,
                         std::size_t other_count);
  void associate_others();
  bool reidentify();
  void prune();
  std::optional<TrackEstimate> report(bool seen);
  // Their helpers.
  Track* followed_track();
  long nearest_track(double zx, double zy, bool others_only) const;
  void acquire(double zx, double zy, const double r[2][2]);
  void measure_followed(std::size_t cluster);
  bool seen_past(double x, double y) const;
  void add_detection(double x, double y, std::size_t laser_candidates);

  TrackerOptions options_;
  Step step_;
  std::vector<Track> tracks_;
  long followed_ = -1;
  std::int64_t next_id_ = 0;
  bool ever_seen_ = false;
  std::vector<double> previous_;  // the person's points of the last step (odometry frame)
  std::vector<double> previous_here_;
  Clusters clusters_;
  std::vector<PersonEstimate> people_;
  // per cluster, as a person's body (describe_clusters): leg partner, centre (robot frame), in the
  // foreground, static, claimed by another track, taken by a measurement
  std::vector<long> partner_;
  std::vector<double> body_;
  std::vector<std::uint8_t> fg_, static_, claimed_, taken_;
  // the others' association: candidates, the tracks' rows, costs, the assignment, candidates used
  std::vector<PersonCandidate> cand_;
  std::vector<std::size_t> rows_;
  std::vector<double> cost_;
  std::vector<long> assign_;
  std::vector<std::uint8_t> used_;
};

/// The tracks that reach the safety layer as bodies, predicted (atstar.follow's
/// `Follower._safety_people`, its arithmetic): of `count` tracks (robot frame: positions `xy` and
/// velocities `velocity`, pairs; flags 0 / 1), those `confirmed`, or `seen` and not `still`, and not
/// `followed`, in their order; a confirmed one at its velocity, a tentative one standing. `first`
/// (x, y, vx, vy; nullptr: none) comes before them. Row i of `out` (replaced: rows x `steps` x 2) is
/// body i at each of the `steps` `times` (s): velocity x time, then plus the position, each rounded
/// as numpy's `vel[:, None, :] * t[:, None]` then `+= xy[:, None, :]` rounds it. Returns the rows
/// (0 when no track is taken, whatever `first`).
std::size_t predict_bodies(const double* xy, const double* velocity, const std::uint8_t* confirmed,
                           const std::uint8_t* seen, const std::uint8_t* still, const std::uint8_t* followed,
                           std::size_t count, const double* first, const double* times, std::size_t steps,
                           std::vector<double>& out);

/// The Hungarian method on an `rows` x `cols` cost matrix (row-major): the assignment of rows to
/// columns of least total cost, each row and column used at most once; a cost of +infinity is a
/// pair that may not be assigned. `out[r]` is row r's column or -1.
void assign_least_cost(const double* cost, std::size_t rows, std::size_t cols, std::vector<long>& out);

}  // namespace atstar
