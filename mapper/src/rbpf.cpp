// Rao-Blackwellized particle filter for grid SLAM: Grisetti, Stachniss, Burgard, "Improved
// Techniques for Grid Mapping with Rao-Blackwellized Particle Filters", IEEE T-RO 23(1), 2007,
// Table I (the algorithm), eq. (19)-(20) (weights), Sec. IV-B (selective resampling).
#include "mapper/rbpf.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <unordered_set>

#include "mapper/resampling.h"
#include "tile.h"

namespace rbpf::mapper {
namespace {

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace

std::uint64_t StreamSeed(std::uint64_t seed, std::uint64_t update, std::uint64_t index) {
  return SplitMix64(SplitMix64(SplitMix64(seed) ^ update) ^ index);
}

GridParams GridParamsFrom(const MapperOptions& o) {
  GridParams g;
  g.resolution_m = o.delta_m;
  g.p_hit = o.occupancy.hit;
  g.p_miss = o.occupancy.miss;
  g.p_min = o.occupancy.min;
  g.p_max = o.occupancy.max;
  g.field_radius = o.kernel_size + 1;
  return g;
}

RbpfSlam::RbpfSlam(const MapperOptions& options)
    : options_(options),
      pool_(std::make_unique<WorkerPool>(ResolveThreads(options.threads))),
      matcher_(options),
      motion_(options.srr, options.srt, options.str, options.stt),
      start_spread_(options.srr * options.proposal.start_spread,
                    options.srt * options.proposal.start_spread,
                    options.str * options.proposal.start_spread,
                    options.stt * options.proposal.start_spread, 0.0, 0.0),
      proposal_(options, matcher_, motion_),
      laser_odometry_(std::make_unique<LaserOdometry>(options)),
      calibration_(options.odometry_calibration.window_m, options.odometry_calibration.prior_m,
                   options.odometry_calibration.scale, options.srr, options.srt, options.str,
                   options.stt),
      drift_(options.drift) {
  particles_.assign(
      static_cast<size_t>(options.particles),
      Particle{OccupancyGrid(GridParamsFrom(options)), Pose2{}, Pose2{}, 0.0, nullptr});
}

void RbpfSlam::Integrate(Particle& p, const LaserScan& scan) const {
  const Pose2 laser = p.pose * scan.robot_T_laser;
  std::vector<Eigen::Vector2d> ends(local_ends_.size());
  for (size_t k = 0; k < ends.size(); ++k) ends[k] = laser * local_ends_[k];
  p.map.IntegrateScan(laser.translation(), ends, local_hit_);
}

bool RbpfSlam::AddScan(const LaserScan& scan) {
  const Pose2 lo = options_.odometry_correction.enabled ? laser_odometry_->Track(scan) : Pose2{};
  return AddScan(scan, lo);
}

bool RbpfSlam::AddScan(const LaserScan& scan, const Pose2& laser_odometry_pose) {
  if (started_) {
    const Pose2 step = Between(last_offered_odom_, scan.odom);
    linear_since_ += step.translation().norm();
    angular_since_ += std::abs(step.theta);
  }
  last_offered_odom_ = scan.odom;
  const bool due = !started_ || linear_since_ >= options_.linear_update_m ||
                   angular_since_ >= options_.angular_update_rad ||
                   (options_.temporal_update_s >= 0.0 &&
                    scan.timestamp_s - last_processed_time_ >= options_.temporal_update_s);
  if (!due) return false;

  // Beam endpoints in the laser frame: hits up to maxUrange; others clear free space only.
  local_ends_.clear();
  local_hit_.clear();
  const double no_return = NoReturnRange(scan, options_.max_range_m);
  const double clear_len = std::min(options_.max_usable_range_m, no_return);
  const BeamDirections& dir = DirectionsOf(scan);
  for (size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const double r = scan.ranges_m[i];
    if (r <= 0.0) continue;
    const bool hit = r < no_return && r <= options_.max_usable_range_m;
    const double len = hit ? r : clear_len;
    local_ends_.emplace_back(len * dir.cos[i], len * dir.sin[i]);
    local_hit_.push_back(hit);
  }

  const int n = static_cast<int>(particles_.size());
  const int step_index = static_cast<int>(stats_.updates);
  if (!started_) {
    Particle& first = particles_[0];
    first.pose = first.estimate = scan.odom;
    Integrate(first, scan);
    first.node = std::make_shared<TrajectoryNode>(first.pose, step_index, nullptr);
    for (int i = 1; i < n; ++i) particles_[static_cast<size_t>(i)] = first;
    if (options_.drift.enabled) drift_.Update(first.pose, Eigen::Matrix3d::Zero());
    started_ = true;
  } else {
    const Pose2 u_raw = Between(last_processed_odom_, scan.odom);
    const bool calibrate = options_.odometry_calibration.enabled;
    const Pose2 u = calibrate ? calibration_.Correct(u_raw) : u_raw;
    const Pose2 u_start = options_.odometry_correction.enabled
                              ? Between(laser_odometry_at_update_, laser_odometry_pose)
                              : u;
    const std::vector<Eigen::Vector2f> points = matcher_.MatchPoints(scan);
    std::vector<char> fell_back(static_cast<size_t>(n), 0);
    std::vector<Pose2> steps(calibrate ? static_cast<size_t>(n) : 0);
    // Each particle's scan-match covariance in the world frame, for the drift model: the fitted
    // proposal's, or on fallback the motion model's for this step.
    const bool drift = options_.drift.enabled;
    std::vector<Eigen::Matrix3d> match_cov(drift ? static_cast<size_t>(n) : 0);
    pool_->ParallelFor(n, [&](int i) {
      Particle& p = particles_[static_cast<size_t>(i)];
      const Pose2 previous = p.pose;
      std::mt19937_64 rng(StreamSeed(options_.seed, stats_.updates, static_cast<std::uint64_t>(i)));
      // Each particle starts its search from its own draw of a narrowed motion model around the
      // prediction (GMapping's drawFromMotion + optimize, with the spread scaled by
      // proposal.startSpread): diverse where the scan is ambiguous, yet within the basin.
      const Pose2 start = start_spread_.Sample(p.pose, u_start, rng);
      const ProposalDraw d = proposal_.Draw(p.map, p.pose, u, start, points, rng);
      p.pose = d.pose;
      p.estimate = d.mean;
      p.log_weight += d.log_weight_increment;
      fell_back[static_cast<size_t>(i)] = d.fallback;
      if (drift)
        match_cov[static_cast<size_t>(i)] = d.fallback ? MotionCovariance(previous, u) : d.fit.cov;
      if (calibrate) steps[static_cast<size_t>(i)] = Between(previous, d.mean);
      // The scan goes into the map at the drawn pose before resampling (GMapping integrates
      // after): the copies resampling makes of a particle share the result instead of each
      // writing the same scan into its own clones of the same tiles, and the update needs one
      // pass over the particles, not two. A copy's map is the same either way.
      Integrate(p, scan);
      p.node = std::make_shared<TrajectoryNode>(p.pose, p.estimate, step_index, p.node);
    });
    // Every particle has integrated and none has died yet: the update's peak of live tiles.
    stats_.peak_live_tiles = std::max(stats_.peak_live_tiles, Tile::live.load());
    stats_.proposals += static_cast<size_t>(n);
    stats_.fallbacks += static_cast<size_t>(std::count(fell_back.begin(), fell_back.end(), 1));

    std::vector<double> lw(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i)
      lw[static_cast<size_t>(i)] = particles_[static_cast<size_t>(i)].log_weight;
    const std::vector<double> w = NormalizeLogWeights(lw);
    stats_.last_neff = EffectiveSampleSize(w);
    if (calibrate) Calibrate(u_raw, steps, fell_back, w);
    if (drift) UpdateDrift(w, match_cov);
    if (stats_.last_neff < options_.resample_threshold * n) {
      std::mt19937_64 rng(StreamSeed(options_.seed, stats_.updates, static_cast<std::uint64_t>(n)));
      const double u0 = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
      const std::vector<int> pick = LowVarianceResample(w, u0);
      // The last copy of each survivor is moved, not copied, so that resampling never holds
      // two full sets of tile directories.
      std::vector<Particle> next;
      next.reserve(static_cast<size_t>(n));
      for (size_t m = 0; m < pick.size(); ++m) {
        Particle& src = particles_[static_cast<size_t>(pick[m])];
        const bool last = m + 1 == pick.size() || pick[m + 1] != pick[m];
        next.push_back(last ? std::move(src) : src);
      }
      particles_ = std::move(next);
      for (Particle& p : particles_) p.log_weight = 0.0;
      ++stats_.resamples;
    } else {
      // Keep weights bounded: subtract the max (weights are relative).
      const double m = *std::max_element(lw.begin(), lw.end());
      for (Particle& p : particles_) p.log_weight -= m;
    }
  }
  last_processed_odom_ = scan.odom;
  laser_odometry_at_update_ = laser_odometry_pose;
  last_processed_time_ = scan.timestamp_s;
  linear_since_ = angular_since_ = 0.0;
  ++stats_.updates;
  stats_.peak_live_tiles = std::max(stats_.peak_live_tiles, Tile::live.load());
  return true;
}

Eigen::Matrix3d RbpfSlam::MotionCovariance(const Pose2& prev, const Pose2& u) const {
  // The motion model's noise is independent in the previous robot frame: rotate its x-y block.
  const Eigen::Vector3d s = motion_.Sigmas(u);
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  const double c = std::cos(prev.theta), sn = std::sin(prev.theta);
  R.topLeftCorner<2, 2>() << c, -sn, sn, c;
  return R * s.cwiseProduct(s).asDiagonal() * R.transpose();
}

void RbpfSlam::UpdateDrift(const std::vector<double>& w,
                           const std::vector<Eigen::Matrix3d>& match_cov) {
  std::vector<Pose2> poses;
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < particles_.size(); ++i) {
    poses.push_back(particles_[i].pose);
    m += w[i] * match_cov[i];
  }
  drift_.Update(FitPoseGaussian(poses, w, CovarianceFloor{0.0, 0.0}).mean, m);
}

void RbpfSlam::Calibrate(const Pose2& u_raw, const std::vector<Pose2>& steps,
                         const std::vector<char>& fell_back, const std::vector<double>& w) {
  // The filter's step: the weighted mean of the particles' proposal steps (θ as a circular mean),
  // over the particles whose proposal matched the scan; none matched: nothing learnt.
  double sw = 0.0, x = 0.0, y = 0.0, c = 0.0, s = 0.0;
  for (size_t i = 0; i < steps.size(); ++i) {
    if (fell_back[i]) continue;
    sw += w[i];
    x += w[i] * steps[i].x;
    y += w[i] * steps[i].y;
    c += w[i] * std::cos(steps[i].theta);
    s += w[i] * std::sin(steps[i].theta);
  }
  if (sw > 0.0) calibration_.Observe(u_raw, Pose2{x / sw, y / sw, std::atan2(s, c)});
  stats_.heading_drift_rad_per_m = calibration_.heading_drift_rad_per_m();
  stats_.odometry_scale_error = calibration_.scale_error();
}

std::size_t RbpfSlam::BestParticleIndex() const {
  size_t best = 0;
  for (size_t i = 1; i < particles_.size(); ++i)
    if (particles_[i].log_weight > particles_[best].log_weight) best = i;
  return best;
}

std::vector<double> RbpfSlam::Weights() const {
  std::vector<double> lw;
  for (const Particle& p : particles_) lw.push_back(p.log_weight);
  return NormalizeLogWeights(lw);
}

PoseGaussian RbpfSlam::CloudEstimate(const CovarianceFloor& floor) const {
  std::vector<Pose2> poses;
  for (const Particle& p : particles_) poses.push_back(p.pose);
  return FitPoseGaussian(poses, Weights(), floor);
}

PoseGaussian RbpfSlam::PoseEstimate(const CovarianceFloor& floor) const {
  PoseGaussian g = CloudEstimate(floor);
  if (options_.drift.enabled) g.cov += drift_.Covariance();
  return g;
}

std::size_t RbpfSlam::DistinctTiles() const {
  std::unordered_set<const Tile*> seen;
  for (const Particle& p : particles_)
    GridStorage::ForEachTileAt(p.map, [&](const Tile* t, int, int) { seen.insert(t); });
  return seen.size();
}

}  // namespace rbpf::mapper
