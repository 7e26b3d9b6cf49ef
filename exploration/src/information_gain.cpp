// Information-gain exploration on a Rao-Blackwellized particle filter: Stachniss, Grisetti,
// Burgard, "Information Gain-based Exploration Using Rao-Blackwellized Particle Filters", RSS
// 2005. Sec. IV (uncertainty of the filter, eq. 5-9), Sec. V (expected information gain of an
// action from observations simulated in each particle's map, eq. 10-13; utility eq. 14).
#include "exploration/information_gain.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <numeric>
#include <optional>

#include "exploration/navigation.h"

namespace rbpf::exploration {

namespace {

// No slot: the key of cell (INT32_MIN, 0), which no map reaches.
constexpr std::int64_t kEmpty = std::numeric_limits<std::int64_t>::min();
// The score of an action no tier evaluated (budget): below every evaluated one, the shorter path
// first.
constexpr double kUnevaluatedScore = -1e12;

std::int64_t Key(int i, int j) {  // (i, j) packed without shifting a negative value
  return static_cast<std::int64_t>(
      (static_cast<std::uint64_t>(static_cast<std::uint32_t>(i)) << 32) |
      static_cast<std::uint32_t>(j));
}

std::uint64_t Hash(std::int64_t k) {
  std::uint64_t x = static_cast<std::uint64_t>(k);
  x ^= x >> 33;
  x *= 0xff51afd7ed558ccdull;
  x ^= x >> 33;
  return x;
}

// Binary entropy [bits] of the cell whose log-odds is l, tabulated over [-8, 8] in 1/64 steps
// and interpolated linearly (error below 1e-4 bits); and the same function at each stored int8
// log-odds value, precomputed.
struct EntropyTable {
  std::array<double, 1025> lut{};
  std::array<double, 256> of_cell{};
  EntropyTable() {
    for (size_t k = 0; k < lut.size(); ++k) {
      const double x = -8.0 + static_cast<double>(k) / 64.0;
      lut[k] = BinaryEntropyBits(1.0 / (1.0 + std::exp(-x)));
    }
    for (int v = -128; v < 128; ++v)
      of_cell[static_cast<size_t>(v + 128)] = Of(v / mapper::kLogOddsScale);
  }
  double Of(double l) const {
    const double f = (std::clamp(l, -8.0, 8.0) + 8.0) * 64.0;
    const size_t k = std::min<size_t>(static_cast<size_t>(f), lut.size() - 2);
    const double t = f - static_cast<double>(k);
    return lut[k] + t * (lut[k + 1] - lut[k]);
  }
};
const EntropyTable kEntropy;

}  // namespace

CellOverlay::CellOverlay() : slots_(1u << 10, Slot{kEmpty, 0.0f, 0.0f}), mask_((1u << 10) - 1) {}

void CellOverlay::SetWindow(const mapper::CellBox& box) {
  Clear();
  ww_ = wh_ = 0;
  if (box.empty()) return;
  const std::int64_t w = std::int64_t{box.max.x()} - box.min.x() + 1;
  const std::int64_t h = std::int64_t{box.max.y()} - box.min.y() + 1;
  if (w * h > (std::int64_t{1} << 23)) return;
  wx0_ = box.min.x();
  wy0_ = box.min.y();
  ww_ = static_cast<int>(w);
  wh_ = static_cast<int>(h);
  if (dense_.size() < static_cast<size_t>(w * h))
    dense_.assign(static_cast<size_t>(w * h), DenseCell{0, 0.0f, 0.0f});
}

void CellOverlay::Clear() {
  for (const Touched& e : order_)
    if (e.ref < 0) slots_[static_cast<size_t>(~e.ref)].key = kEmpty;
  order_.clear();
  hashed_ = 0;
  if (++stamp_ == 0) {  // wrapped: no stale stamp may equal a future one
    for (auto& c : dense_) c.stamp = 0;
    stamp_ = 1;
  }
}

void CellOverlay::Grow() {
  std::vector<Slot> old;
  old.swap(slots_);
  slots_.assign(old.size() * 2, Slot{kEmpty, 0.0f, 0.0f});
  mask_ = slots_.size() - 1;
  for (Touched& e : order_) {
    if (e.ref >= 0) continue;
    const Slot& o = old[static_cast<size_t>(~e.ref)];
    std::uint64_t h = Hash(o.key) & mask_;
    while (slots_[h].key != kEmpty) h = (h + 1) & mask_;
    slots_[h] = o;
    e.ref = ~static_cast<std::int64_t>(h);
  }
}

void CellOverlay::AddHashed(int i, int j, float hits, float misses) {
  const std::int64_t k = Key(i, j);
  std::uint64_t h = Hash(k) & mask_;
  while (slots_[h].key != kEmpty && slots_[h].key != k) h = (h + 1) & mask_;
  if (slots_[h].key == kEmpty) {
    if (2 * (hashed_ + 1) > slots_.size()) {
      Grow();
      AddHashed(i, j, hits, misses);
      return;
    }
    slots_[h] = {k, 0.0f, 0.0f};
    order_.push_back({i, j, ~static_cast<std::int64_t>(h)});
    ++hashed_;
  }
  slots_[h].hits += hits;
  slots_[h].misses += misses;
}

double CellOverlay::EntropyReductionBits(const mapper::OccupancyGrid& base) const {
  // The mapper's own steps and bounds (quantized as its cells store them): with the unquantized
  // ones a cell at a bound would move off it (l_min = -1.992 against a stored -2.0), and every
  // clamped free cell a beam crosses would count an entropy increase.
  const double s = 1.0 / mapper::kLogOddsScale;
  const double lh = base.hit_step() * s, lm = base.miss_step() * s;
  const double lmin = base.min_log_odds() * s, lmax = base.max_log_odds() * s;
  double sum = 0.0;
  // Touched cells come mostly beam by beam, so mostly block by block.
  mapper::CellReader reader(base);
  for (const Touched& e : order_) {
    const int i = e.i, j = e.j;
    float hits, misses;
    if (e.ref >= 0) {
      const DenseCell& c = dense_[static_cast<size_t>(e.ref)];
      hits = c.hits;
      misses = c.misses;
    } else {
      const Slot& slot = slots_[static_cast<size_t>(~e.ref)];
      hits = slot.hits;
      misses = slot.misses;
    }
    const std::int8_t stored = reader.At(i, j).log_odds;
    const double l0 = stored / mapper::kLogOddsScale;
    const double l1 = std::clamp(l0 + hits * lh + misses * lm, lmin, lmax);
    sum += kEntropy.of_cell[static_cast<size_t>(stored + 128)] - kEntropy.Of(l1);
  }
  return sum;
}

namespace {

// `beams` of the sensor's beam directions, evenly spread over its list.
std::vector<double> PickBeams(const SensorModel& sensor, int beams) {
  std::vector<double> angles;
  const size_t n = sensor.angles_rad.size();
  const size_t k = std::min<size_t>(n, static_cast<size_t>(std::max(1, beams)));
  for (size_t b = 0; b < k; ++b)
    angles.push_back(sensor.angles_rad[k > 1 ? b * (n - 1) / (k - 1) : n / 2]);
  return angles;
}

// Robot-frame endpoints of the beams of a scan simulated in `map` from `pose` that end on an
// occupied cell (its centre).
std::vector<Eigen::Vector2f> SimulatedHits(const mapper::OccupancyGrid& map, const Pose2& pose,
                                           const std::vector<double>& angles, double max_range) {
  const double res = map.resolution();
  std::vector<Eigen::Vector2f> pts;
  const mapper::PointTransform inv(pose.inverse());
  for (double a : angles) {
    mapper::WalkRay(map, pose.x / res, pose.y / res, std::cos(pose.theta + a),
                    std::sin(pose.theta + a), max_range / res,
                    [&](int i, int j, const mapper::GridCell& c) {
                      if (!(c.known() && c.occupied())) return true;
                      const Eigen::Vector2d p = inv(map.CellCenter({i, j}));
                      pts.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
                      return false;
                    });
  }
  return pts;
}

}  // namespace

long SimulateScans(const mapper::OccupancyGrid& map, const std::vector<Pose2>& poses,
                   const SensorModel& sensor, const InformationGainOptions& options,
                   CellOverlay* overlay) {
  const double res = map.resolution();
  const float q = static_cast<float>(std::min(1.0, res / options.unknown_free_path_m));
  const std::vector<double> angles = PickBeams(sensor, options.beams);
  // A known cell gets only misses (free) or only hits (occupied, where the beam ends): one at the
  // bound they push it to stays there, its entropy unchanged, so it is not stored.
  const int at_min = map.min_log_odds(), at_max = map.max_log_odds();
  long cells = 0;
  // Poses along one straight piece of a path share their heading: the beams' directions of the
  // last heading are kept (the same values as computing them again).
  std::vector<double> dir_cos(angles.size()), dir_sin(angles.size());
  double last_theta = std::numeric_limits<double>::quiet_NaN();
  for (const Pose2& pose : poses) {
    if (!(pose.theta == last_theta)) {
      last_theta = pose.theta;
      for (size_t b = 0; b < angles.size(); ++b) {
        dir_cos[b] = std::cos(pose.theta + angles[b]);
        dir_sin[b] = std::sin(pose.theta + angles[b]);
      }
    }
    for (size_t b = 0; b < angles.size(); ++b) {
      float survive = 1.0f;
      cells +=
          mapper::WalkRay(map, pose.x / res, pose.y / res, dir_cos[b], dir_sin[b],
                          sensor.max_range_m / res, [&](int i, int j, const mapper::GridCell& c) {
                            if (c.known()) {
                              if (c.occupied()) {
                                if (c.log_odds != at_max) overlay->Add(i, j, survive, 0.0f);
                                return false;
                              }
                              if (c.log_odds != at_min) overlay->Add(i, j, 0.0f, survive);
                              return true;
                            }
                            overlay->Add(i, j, survive * q, survive * (1.0f - q));
                            survive *= 1.0f - q;
                            return survive >= 0.02f;
                          });
    }
  }
  return cells;
}

std::vector<Pose2> ScanPosesAlong(const std::vector<Eigen::Vector2d>& path,
                                  const InformationGainOptions& options) {
  std::vector<Pose2> poses;
  double heading = 0.0, next = options.path_step_m;
  double along = 0.0;
  for (size_t k = 1; k < path.size(); ++k) {
    const Eigen::Vector2d d = path[k] - path[k - 1];
    const double len = d.norm();
    if (len <= 0.0) continue;
    heading = std::atan2(d.y(), d.x());
    while (along + len >= next) {
      const Eigen::Vector2d p = path[k - 1] + (next - along) / len * d;
      poses.push_back({p.x(), p.y(), heading});
      next += options.path_step_m;
    }
    along += len;
  }
  return poses;
}

std::vector<ParticleView> WeightOrderedSubset(const std::vector<ParticleView>& particles,
                                              const InformationGainOptions& options) {
  std::vector<size_t> order(particles.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return particles[a].weight > particles[b].weight; });
  std::vector<ParticleView> out;
  double mass = 0.0;
  for (size_t idx : order) {
    if (static_cast<int>(out.size()) >= options.max_particles) break;
    if (!out.empty() && mass >= options.particle_mass) break;
    out.push_back(particles[idx]);
    mass += particles[idx].weight;
  }
  for (auto& p : out) p.weight = mass > 0.0 ? p.weight / mass : 1.0 / out.size();
  return out;
}

TrajectoryGain::TrajectoryGain(const std::vector<ParticleView>& subset, const Pose2& planned_on,
                               const SensorModel& sensor, const mapper::MapperOptions& mapper,
                               const InformationGainOptions& options)
    : subset_(subset),
      angles_(PickBeams(sensor, options.beams)),
      max_range_m_(sensor.max_range_m),
      ogain_(mapper.ogain),
      matcher_(mapper) {
  std::vector<const mapper::TrajectoryNode*> leaves;
  for (const auto& p : subset_) {
    weights_.push_back(p.weight);
    leaves.push_back(p.node);
    frames_.push_back(p.pose * planned_on.inverse());
  }
  for (auto& cloud : PoseCloudsAtSteps(leaves, options.trajectory_steps))
    clouds_.emplace_back(std::move(cloud));
  before_ = MeanPoseEntropyBits(clouds_, weights_, PoseEntropyFloor{});
}

size_t TrajectoryGain::PoseHash::operator()(const Pose2& p) const {
  std::uint64_t h = 0;
  for (double v : {p.x, p.y, p.theta}) {
    std::uint64_t b;
    v = v == 0.0 ? 0.0 : v;  // -0.0 == 0.0: one hash for both
    std::memcpy(&b, &v, sizeof b);
    h = Hash(static_cast<std::int64_t>(h ^ b));
  }
  return static_cast<size_t>(h);
}

bool TrajectoryGain::PoseEqual::operator()(const Pose2& a, const Pose2& b) const {
  return a.x == b.x && a.y == b.y && a.theta == b.theta;
}

TrajectoryGain::PoseTerms TrajectoryGain::Evaluate(const Pose2& pose) const {
  const size_t n = subset_.size();
  PoseTerms t{std::vector<char>(n, 0), std::vector<double>(n * n, 0.0)};
  for (size_t j = 0; j < n; ++j) {  // the scan particle j's map would give
    const std::vector<Eigen::Vector2f> z =
        SimulatedHits(*subset_[j].map, frames_[j] * pose, angles_, max_range_m_);
    if (z.empty()) continue;
    t.hits[j] = 1;
    for (size_t i = 0; i < n; ++i)
      t.ll[i * n + j] = matcher_.LogLikelihood(*subset_[i].map, frames_[i] * pose, z);
  }
  return t;
}

void TrajectoryGain::Prepare(const std::vector<const std::vector<Pose2>*>& pose_lists,
                             const std::chrono::steady_clock::time_point* deadline,
                             mapper::WorkerPool* pool) {
  if (subset_.size() < 2) return;
  const size_t base = terms_.size();  // poses of an earlier call stay
  std::vector<Pose2> distinct;
  for (const auto* list : pose_lists)
    for (const Pose2& p : *list)
      if (prepared_.emplace(p, base + distinct.size()).second) distinct.push_back(p);
  terms_.resize(base + distinct.size());
  std::vector<char> done(distinct.size(), 0);
  const auto evaluate = [&](int i) {  // each result in its own slot: any thread count
    const size_t k = static_cast<size_t>(i);
    if (deadline && std::chrono::steady_clock::now() > *deadline) return;
    terms_[base + k] = Evaluate(distinct[k]);
    done[k] = 1;
  };
  if (pool)
    pool->ParallelFor(static_cast<int>(distinct.size()), evaluate);
  else
    for (size_t k = 0; k < distinct.size(); ++k) evaluate(static_cast<int>(k));
  for (size_t k = 0; k < distinct.size(); ++k)  // left to Bits
    if (!done[k]) prepared_.erase(distinct[k]);
}

double TrajectoryGain::Bits(const std::vector<Pose2>& poses) const {
  if (subset_.size() < 2 || poses.empty()) return 0.0;
  const size_t n = subset_.size();
  std::vector<const PoseTerms*> at(poses.size());
  std::vector<PoseTerms> own;  // poses Prepare did not see
  own.reserve(poses.size());
  for (size_t k = 0; k < poses.size(); ++k) {
    const auto it = prepared_.find(poses[k]);
    if (it != prepared_.end()) {
      at[k] = &terms_[it->second];
    } else {
      own.push_back(Evaluate(poses[k]));
      at[k] = &own.back();
    }
  }
  double after = 0.0;
  for (size_t j = 0; j < n; ++j) {
    std::vector<double> lw(n, 0.0);
    double max_lw = -std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < n; ++i) {
      double ll = 0.0;
      for (size_t k = 0; k < poses.size(); ++k)
        if (at[k]->hits[j]) ll += at[k]->ll[i * n + j];
      lw[i] = std::log(weights_[i]) + ll / ogain_;
      max_lw = std::max(max_lw, lw[i]);
    }
    double sum = 0.0;
    for (double& x : lw) sum += (x = std::exp(x - max_lw));
    for (double& x : lw) x /= sum;
    after += weights_[j] * MeanPoseEntropyBits(clouds_, lw, PoseEntropyFloor{});
  }
  return before_ - after;
}

double TrajectoryGainBits(const std::vector<ParticleView>& subset, const Pose2& planned_on,
                          const std::vector<Pose2>& poses, const SensorModel& sensor,
                          const mapper::MapperOptions& mapper,
                          const InformationGainOptions& options) {
  return TrajectoryGain(subset, planned_on, sensor, mapper, options).Bits(poses);
}

std::vector<Pose2> GoalTurnPoses(double arrival_heading, const Pose2& goal,
                                 const InformationGainOptions& options) {
  const Pose2 arrival{goal.x, goal.y, arrival_heading};
  std::vector<Pose2> poses{{goal.x, goal.y, arrival.theta}};
  const double turn = mapper::NormalizeAngle(
      TurnInPlaceTarget(arrival.theta, goal.theta, options.turn_tolerance_rad) - arrival.theta);
  const int steps = static_cast<int>(std::ceil(std::abs(turn) / options.turn_step_rad));
  for (int s = 1; s <= steps; ++s)
    poses.push_back({goal.x, goal.y, mapper::NormalizeAngle(arrival.theta + turn * s / steps)});
  return poses;
}

namespace {

class InformationGainStrategy : public Strategy {
 public:
  InformationGainStrategy(const InformationGainOptions& o, double timeout, bool full)
      : o_(o),
        timeout_(timeout),
        full_(full),
        pool_(std::make_unique<mapper::WorkerPool>(mapper::ResolveThreads(o.threads))) {}
  std::string name() const override { return full_ ? "ig" : "ig-map"; }
  double progress_timeout_s() const override { return timeout_; }
  bool preempts() const override { return false; }

  // Stachniss et al. 2005: generate the actions, evaluate the expected gains of each, and score
  // them (utility = gains - alpha * path).
  std::vector<Candidate> Candidates(const DecisionInput& in) const override {
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<ParticleView> particles;
    Pose2 planned_on = in.robot;
    const std::vector<Action> actions = Generate(in, &particles, &planned_on);
    if (actions.empty()) return {};
    const Gains gains = Evaluate(in, actions, particles, planned_on, t0);
    return Score(in, actions, particles.size(), gains);
  }

 private:
  // An action: its candidate and the poses its scans are simulated at (along the path, at the
  // goal through the turn in place).
  struct Action {
    Candidate c;
    std::vector<Pose2> path_poses, goal_poses;
  };
  // The expected gains of each action and the tier that computed them (0: none, budget).
  struct Gains {
    std::vector<double> map, trajectory;
    std::vector<int> tier;
    std::vector<long> cells;
  };

  // The exploratory actions (each reachable frontier's goal cells, nearest and centroid, at
  // most max_candidates, cheapest first) and, for `ig`, the loop-closing and revisiting ones,
  // with their scan poses; the particle subset and the pose the actions are planned on.
  std::vector<Action> Generate(const DecisionInput& in, std::vector<ParticleView>* particles,
                               Pose2* planned_on) const {
    std::vector<Action> actions;
    auto add = [&](CandidateType type, int frontier, const Eigen::Vector2i& cell, double heading,
                   double cost) {
      actions.push_back({CandidateAt(*in.map, type, frontier, cell, heading, cost), {}, {}});
    };
    for (size_t f = 0; f < in.frontiers->size(); ++f) {
      const Frontier& fr = (*in.frontiers)[f];
      if (!fr.reachable()) continue;
      add(CandidateType::kFrontier, static_cast<int>(f), fr.nearest_goal, fr.heading,
          fr.nearest_cost_m);
      if (fr.centroid_goal.x() >= 0 && fr.centroid_goal != fr.nearest_goal)
        add(CandidateType::kFrontier, static_cast<int>(f), fr.centroid_goal, fr.heading,
            fr.centroid_cost_m);
    }
    // No frontier left: exploration is over, whatever loops could still be closed.
    if (actions.empty()) return {};
    std::stable_sort(actions.begin(), actions.end(),
                     [](const Action& a, const Action& b) { return a.c.path_m < b.c.path_m; });
    if (static_cast<int>(actions.size()) > o_.max_candidates)
      actions.resize(static_cast<size_t>(o_.max_candidates));

    if (in.filter && !in.filter->particles.empty()) {
      *particles = WeightOrderedSubset(in.filter->particles, o_);
      *planned_on = particles->front().pose;
    }
    if (full_ && !particles->empty()) AddRevisitingActions(in, particles->front(), add);

    for (Action& a : actions) {
      const std::vector<Eigen::Vector2d> path =
          in.wavefront->PathTo(a.c.goal_cell.x(), a.c.goal_cell.y());
      a.path_poses = ScanPosesAlong(path, o_);
      double arrival = in.robot.theta;
      if (path.size() >= 2) {
        const Eigen::Vector2d d = path.back() - path[path.size() - 2];
        arrival = std::atan2(d.y(), d.x());
      }
      a.goal_poses = GoalTurnPoses(arrival, a.c.goal, o_);
    }
    return actions;
  }

  // The map term of every action in every particle's map and, for `ig`, the trajectory term, in
  // tiers when there is a budget (tier 1: the goal's scans only; tier 2: all of them).
  Gains Evaluate(const DecisionInput& in, const std::vector<Action>& actions,
                 const std::vector<ParticleView>& particles, const Pose2& planned_on,
                 std::chrono::steady_clock::time_point t0) const {
    const SensorModel sensor = in.filter ? in.filter->sensor : SensorModel{};
    const mapper::MapperOptions* mapper = in.filter ? in.filter->mapper : nullptr;
    // Between decisions the loop only asks whether the goal's frontier is still there: no gains.
    const int tiers = in.ranking_only ? 0 : 2;
    std::optional<TrajectoryGain> trajectory;
    if (full_ && mapper && tiers > 0 && !particles.empty())
      trajectory.emplace(particles, planned_on, sensor, *mapper, o_);
    Gains g{std::vector<double>(actions.size(), 0.0), std::vector<double>(actions.size(), 0.0),
            std::vector<int>(actions.size(), 0), std::vector<long>(actions.size(), 0)};
    const double budget = o_.budget_s;
    const auto deadline = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                   std::chrono::duration<double>(budget));
    // The overlay's dense window (when gains are computed): every evaluated map's known cells
    // and a laser range around.
    mapper::CellBox window;
    for (size_t n = 0; tiers > 0 && n < particles.size(); ++n) {
      const mapper::OccupancyGrid& map = *particles[n].map;
      const mapper::CellBox b = map.KnownBounds();
      if (b.empty()) continue;
      const int margin = static_cast<int>(std::ceil(sensor.max_range_m / map.resolution())) + 2;
      const Eigen::Array2i lo = b.min - margin, hi = b.max + margin;
      const bool first = window.empty();
      window.min = first ? lo : window.min.min(lo);
      window.max = first ? hi : window.max.max(hi);
    }
    // Tier 1 (the goal's scans) is the fallback a budget may stop at; without a budget tier 2,
    // which contains those scans, is computed for every action anyway.
    for (int t = budget > 0.0 ? 1 : 2; t <= tiers && !particles.empty(); ++t) {
      if (t == 2 && trajectory) {  // the trajectory term's per-pose work, once per pose
        std::vector<const std::vector<Pose2>*> lists;
        for (const Action& a : actions) {
          lists.push_back(&a.path_poses);
          lists.push_back(&a.goal_poses);
        }
        trajectory->Prepare(lists, budget > 0.0 ? &deadline : nullptr, pool_.get());
      }
      // One task per (action, particle), and the trajectory term one per action, handed out
      // longest path first (actions are sorted shortest first), so that the threads finish
      // together; each result lands in its own slot and is summed in particle order as before.
      const size_t np = particles.size(), pairs = actions.size() * np;
      std::vector<double> pair_gain(pairs, 0.0), bits(actions.size(), 0.0);
      std::vector<long> pair_cells(pairs, 0);
      std::vector<char> pair_done(pairs, 0), bits_done(actions.size(), 0);
      const bool with_bits = trajectory && t == 2;
      auto over_budget = [&] {
        return budget > 0.0 && std::chrono::steady_clock::now() > deadline;
      };
      std::vector<std::vector<Pose2>> scan_poses(actions.size());  // this tier's, per action
      for (size_t k = 0; k < actions.size(); ++k) {
        if (t == 2) scan_poses[k] = actions[k].path_poses;
        scan_poses[k].insert(scan_poses[k].end(), actions[k].goal_poses.begin(),
                             actions[k].goal_poses.end());
      }
      // Each of the pool's threads takes tasks from the counters until none is left: first the
      // map term's pairs, then (without waiting for the others) the trajectory term's actions.
      std::atomic<size_t> next_pair{0}, next_action{0};
      pool_->ParallelFor(pool_->threads(), [&](int) {
        CellOverlay overlay;
        overlay.SetWindow(window);
        for (size_t r; (r = next_pair.fetch_add(1)) < pairs;) {
          const size_t q = pairs - 1 - r, k = q / np;
          if (over_budget()) continue;
          const ParticleView& p = particles[q % np];
          const Pose2 frame = p.pose * planned_on.inverse();
          std::vector<Pose2> local = scan_poses[k];
          for (Pose2& x : local) x = frame * x;
          overlay.Clear();
          pair_cells[q] = SimulateScans(*p.map, local, sensor, o_, &overlay);
          pair_gain[q] = p.weight * overlay.EntropyReductionBits(*p.map);
          pair_done[q] = 1;
        }
        if (with_bits) {
          for (size_t r; (r = next_action.fetch_add(1)) < actions.size();) {
            const size_t k = actions.size() - 1 - r;
            if (over_budget()) continue;
            bits[k] = trajectory->Bits(scan_poses[k]);
            bits_done[k] = 1;
          }
        }
      });
      for (size_t k = 0; k < actions.size(); ++k) {  // actions this tier finished
        bool done = !with_bits || bits_done[k];
        for (size_t n = 0; n < np; ++n) done = done && pair_done[k * np + n];
        if (!done) continue;
        double gain = 0.0;
        long c = 0;
        for (size_t n = 0; n < np; ++n) {
          gain += pair_gain[k * np + n];
          c += pair_cells[k * np + n];
        }
        if (with_bits) g.trajectory[k] = bits[k];
        g.map[k] = gain;
        g.cells[k] = c;
        g.tier[k] = t;
      }
    }
    return g;
  }

  // U = E[dH_map] + E[dH_traj] - alpha * path for each action, and its logged terms.
  std::vector<Candidate> Score(const DecisionInput& in, const std::vector<Action>& actions,
                               size_t particles, const Gains& g) const {
    std::vector<Candidate> out;
    for (size_t k = 0; k < actions.size(); ++k) {
      Candidate c = actions[k].c;
      const double utility = g.map[k] + g.trajectory[k] - o_.alpha * c.path_m;
      // A loop-closing or revisiting action must pay for its path (U > 0): the robot has to go
      // to every frontier to finish exploring, whatever their utility, but not to these. Taking
      // the least negative one instead keeps the robot closing loops worth nothing once the map
      // is done (measured on cave: 230 m after full coverage).
      if (c.type != CandidateType::kFrontier && g.tier[k] > 0 && !in.ranking_only && utility <= 0.0)
        continue;
      // Actions no tier reached (budget) rank below every evaluated one.
      c.score = g.tier[k] > 0 ? utility : kUnevaluatedScore - c.path_m;
      if (in.ranking_only) c.score = -c.path_m;
      c.terms = {{"map_gain_bits", g.map[k]},
                 {"trajectory_gain_bits", g.trajectory[k]},
                 {"path_m", c.path_m},
                 {"utility", utility},
                 {"tier", g.tier[k]},
                 {"particles", static_cast<double>(particles)},
                 {"ray_cells", static_cast<double>(g.cells[k])}};
      c.predicted_map_gain_bits = g.map[k];
      out.push_back(std::move(c));
    }
    return out;
  }

  // Loop-closing and place-revisiting actions on the heaviest particle's trajectory.
  template <class Add>
  void AddRevisitingActions(const DecisionInput& in, const ParticleView& best, Add&& add) const {
    const std::vector<const mapper::TrajectoryNode*> path = mapper::PathTo(best.node);
    if (path.size() < 2) return;
    std::vector<double> back(path.size(), 0.0);  // distance back along the trajectory
    for (size_t t = path.size() - 1; t-- > 0;)
      back[t] =
          back[t + 1] + (path[t + 1]->pose().translation() - path[t]->pose().translation()).norm();
    struct Place {
      Eigen::Vector2i cell;
      double heading, cost, back;
    };
    std::vector<Place> loops, revisits;
    double next_revisit = o_.revisit_spacing_m;
    for (size_t t = path.size(); t-- > 0;) {
      const Pose2& p = path[t]->pose();
      const Eigen::Vector2i cell = in.map->CellOf(p.translation());
      if (!in.map->Inside(cell.x(), cell.y())) continue;
      const double cost = in.wavefront->Cost(cell.x(), cell.y());
      if (!std::isfinite(cost) || cost < 1.0 || !in.costmap->Traversable(cell.x(), cell.y()))
        continue;
      if (back[t] >= o_.loop_min_m && cost <= o_.loop_ratio * back[t])
        loops.push_back({cell, p.theta, cost, back[t]});
      else if (back[t] >= next_revisit) {
        revisits.push_back({cell, p.theta, cost, back[t]});
        next_revisit = back[t] + o_.revisit_spacing_m;
      }
    }
    auto pick = [&](std::vector<Place>& places, int max, CandidateType type,
                    std::vector<Eigen::Vector2d>& taken) {
      std::stable_sort(places.begin(), places.end(),
                       [](const Place& a, const Place& b) { return a.cost < b.cost; });
      int n = 0;
      for (const Place& pl : places) {
        if (n >= max) break;
        const Eigen::Vector2d c = in.map->Center(pl.cell.x(), pl.cell.y());
        bool near = false;
        for (const auto& q : taken) near = near || (q - c).norm() < 3.0;
        if (near) continue;
        taken.push_back(c);
        add(type, -1, pl.cell, pl.heading, pl.cost);
        ++n;
      }
    };
    std::vector<Eigen::Vector2d> taken;
    pick(loops, o_.max_loop_actions, CandidateType::kLoopClosing, taken);
    pick(revisits, o_.max_revisit_actions, CandidateType::kRevisit, taken);
  }

  InformationGainOptions o_;
  double timeout_;
  bool full_;
  std::unique_ptr<mapper::WorkerPool> pool_;  // a decision's threads (sleeping between them)
};

}  // namespace

std::unique_ptr<Strategy> MakeInformationGainMapStrategy(const InformationGainOptions& options,
                                                         double progress_timeout_s) {
  return std::make_unique<InformationGainStrategy>(options, progress_timeout_s, false);
}

std::unique_ptr<Strategy> MakeInformationGainStrategy(const InformationGainOptions& options,
                                                      double progress_timeout_s) {
  return std::make_unique<InformationGainStrategy>(options, progress_timeout_s, true);
}

}  // namespace rbpf::exploration
