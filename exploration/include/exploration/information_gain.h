#pragma once

#include <Eigen/Core>
#include <chrono>
#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include "exploration/entropy.h"
#include "exploration/strategy.h"
#include "exploration/turn.h"
#include "mapper/occupancy_grid.h"
#include "mapper/scan_matcher.h"
#include "mapper/worker_pool.h"

namespace rbpf::exploration {

// Options of the information-gain planner (exploration/config/default.yaml, "ig").
struct InformationGainOptions {
  int threads = 0;           // threads of a decision (0: the cores); any count gives the same terms
  double alpha = 300.0;      // utility = expected gain [bits] - alpha * path length [m]
  int beams = 61;            // simulated beams per scan (evenly picked from the laser's)
  double path_step_m = 1.0;  // one simulated scan per this much path (the mapper's
                             // linearUpdate), plus the goal and its turn in place
  double turn_step_rad = 0.5;  // scans during the turn at the goal (the angularUpdate)
  double turn_tolerance_rad = kMinTurnTolerance_rad;  // the turn at the goal stops this far
                                                      // from the goal's heading (the loop sets it:
                                                      // see TurnInPlaceTarget)
  double unknown_free_path_m = 3.0;  // mean distance a beam travels through unknown cells
  double particle_mass = 0.9;        // particles, heaviest first, until this weight is covered ...
  int max_particles = 10;            // ... but at most this many
  int max_candidates = 64;           // actions evaluated per decision, cheapest path first
  double budget_s = 0.0;             // > 0: past this wall time the best so far is answered
                                     // (cheaper tier first); 0: no limit (reproducible)
  // ig only: the trajectory term and the actions that re-enter known terrain.
  int trajectory_steps = 200;      // filter steps the trajectory entropy is evaluated on
  double loop_min_m = 10.0;        // loop-closing: at least this far back along the trajectory,
  double loop_ratio = 0.5;         // and at most this fraction of that through the map
  int max_loop_actions = 8;        // loop-closing actions per decision (cheapest first)
  int max_revisit_actions = 4;     // place-revisiting actions per decision (cheapest first)
  double revisit_spacing_m = 5.0;  // candidate places along the trajectory, this far apart
};

// A sparse overlay of expected log-odds changes over a grid: never a map copy. Each touched cell
// keeps the expected number of hit and miss updates the simulated beams bring. Cells inside the
// window (SetWindow) live in a dense, generation-stamped array (beams touch neighbouring cells,
// which a dense array keeps close in memory), all others in an open-addressing hash table; the
// result does not depend on the window (cells are summed in the order they were first touched).
class CellOverlay {
 public:
  CellOverlay();
  // Cells of `box` go to the dense array (empty box or more than 8M cells: none). Clears.
  void SetWindow(const mapper::CellBox& box);
  void Clear();
  void Add(int i, int j, float hits, float misses) {
    const std::int64_t di = std::int64_t{i} - wx0_, dj = std::int64_t{j} - wy0_;
    if (di >= 0 && dj >= 0 && di < ww_ && dj < wh_) {
      const std::int64_t d = dj * ww_ + di;
      DenseCell& c = dense_[static_cast<size_t>(d)];
      if (c.stamp != stamp_) {
        c = {stamp_, 0.0f, 0.0f};
        order_.push_back({i, j, d});
      }
      c.hits += hits;
      c.misses += misses;
      return;
    }
    AddHashed(i, j, hits, misses);
  }
  // Expected entropy reduction of `base` under the overlay [bits], each cell's expected update
  // applied at once and clamped as the mapper clamps: sum over touched cells of
  // H(l) - H(clamp(l + hits l_hit + misses l_miss)).
  double EntropyReductionBits(const mapper::OccupancyGrid& base) const;
  size_t size() const { return order_.size(); }

 private:
  struct Slot {
    std::int64_t key;
    float hits, misses;
  };
  struct DenseCell {
    std::uint32_t stamp;  // == stamp_: touched since the last Clear
    float hits, misses;
  };
  void Grow();
  void AddHashed(int i, int j, float hits, float misses);
  std::vector<Slot> slots_;
  std::uint64_t mask_;
  size_t hashed_ = 0;  // slots in use
  std::vector<DenseCell> dense_;
  int wx0_ = 0, wy0_ = 0, ww_ = 0, wh_ = 0;
  std::uint32_t stamp_ = 1;
  // Touched cells in first-touch order, each with its dense index (>= 0) or ~slot (< 0).
  struct Touched {
    int i, j;
    std::int64_t ref;
  };
  std::vector<Touched> order_;
};

// Simulated observations of one particle: a scan from every pose of `poses` (robot poses in the
// particle's frame), ray-cast in the particle's map and integrated into `overlay`. A beam runs
// from the sensor through known-free cells; it ends with a hit at the first occupied cell. In
// unknown cells it is stopped with probability resolution / unknown_free_path_m per cell (the
// chance the unknown holds a wall there), so each cell along it counts a miss weighted by the
// probability that the beam got that far, and a hit weighted by the probability it stopped there;
// a beam whose survival drops below 2 % is cut short. Returns the cells traversed (its cost).
long SimulateScans(const mapper::OccupancyGrid& map, const std::vector<Pose2>& poses,
                   const SensorModel& sensor, const InformationGainOptions& options,
                   CellOverlay* overlay);

// The poses at which the robot would take scans on the way along `path` (map frame): every
// path_step_m of travel, heading along the path (the mapper processes a scan per linearUpdate).
std::vector<Pose2> ScanPosesAlong(const std::vector<Eigen::Vector2d>& path,
                                  const InformationGainOptions& options);

// The scans at the goal: on arrival (heading `arrival_heading`), then through the turn in place
// toward the goal's heading (to TurnInPlaceTarget with turn_tolerance_rad, as the navigation
// turns), one per turn_step_rad (the mapper's angularUpdate).
std::vector<Pose2> GoalTurnPoses(double arrival_heading, const Pose2& goal,
                                 const InformationGainOptions& options);

// The particles evaluated: heaviest first until particle_mass of the weight is covered, at most
// max_particles; their weights renormalized. Ties keep the filter's order.
std::vector<ParticleView> WeightOrderedSubset(const std::vector<ParticleView>& particles,
                                              const InformationGainOptions& options);

// Stachniss, Grisetti, Burgard, RSS 2005, Sec. V, map term: exploratory actions (the frontier
// goals), E[I(a)] = sum_i w_i I_i(a) with I_i the map-entropy reduction of the scans simulated
// along the action's path in particle i's map (the path expressed relative to the robot, so
// in particle i's frame it starts at particle i's pose), U(a) = E[I(a)] - alpha cost(a).
// With a budget (budget_s > 0) in tiers: first the scans at the goal (arrival + turn) for every
// action, then all its scans (path and goal); actions not reached in a tier keep their previous
// tier's value. Without a budget only the second tier runs (it contains the first).
std::unique_ptr<Strategy> MakeInformationGainMapStrategy(const InformationGainOptions& options,
                                                         double progress_timeout_s);

// The trajectory term (Stachniss et al. 2005, Sec. V-B): how much the observations of an action
// would concentrate the particles. For each particle j of the subset taken as the truth, the
// scans along the action are simulated in m_j (only beams that end on an occupied cell: a beam
// into unknown space tells nothing about the pose); every particle i is re-weighted by the
// likelihood of those endpoints in its own map at its own version of the path,
// w'_i ∝ w_i p(z_j | m_i, x_i)^(1/ogain) (the mapper's tempered likelihood field); the gain is
// H(x_{1:t}; w) - sum_j w_j H(x_{1:t}; w'^(j)), the trajectory entropy (MeanPoseEntropyBits
// on PoseCloudsAtSteps: at most trajectory_steps evenly spaced steps) before and expected after.
// This is what makes closing a loop worth something: where particles' maps disagree, the
// observation tells them apart. Cost: subset^2 x scans x beams likelihood evaluations plus subset x
// scans ray casts. `poses`: the action's scan poses in the frame of `planned_on` (the heaviest
// particle's pose). What does not depend on the action (the pose clouds, the entropy before, the
// frames, the likelihood model) is prepared once per decision by the constructor.
class TrajectoryGain {
 public:
  TrajectoryGain(const std::vector<ParticleView>& subset, const Pose2& planned_on,
                 const SensorModel& sensor, const mapper::MapperOptions& mapper,
                 const InformationGainOptions& options);
  // Evaluates, once for every distinct pose of `pose_lists` (actions' paths share their first
  // stretch, and their scan poses there are the same numbers), what Bits needs of it: the
  // scan each particle's map gives there and its log-likelihood in every particle's map. Runs
  // on the pool's threads (serially without one); past `deadline` (if set) it leaves the
  // remaining poses to Bits. Optional: Bits gives the same result (bit for bit) with or without
  // it.
  void Prepare(const std::vector<const std::vector<Pose2>*>& pose_lists,
               const std::chrono::steady_clock::time_point* deadline = nullptr,
               mapper::WorkerPool* pool = nullptr);
  double Bits(const std::vector<Pose2>& poses) const;

 private:
  struct PoseTerms {         // of one scan pose
    std::vector<char> hits;  // [j]: particle j's map gives a scan with a hit there
    std::vector<double> ll;  // [i * n + j]: log-likelihood of j's scan in i's map
  };
  PoseTerms Evaluate(const Pose2& pose) const;
  struct PoseHash {
    size_t operator()(const Pose2& p) const;
  };
  struct PoseEqual {
    bool operator()(const Pose2& a, const Pose2& b) const;
  };
  std::unordered_map<Pose2, size_t, PoseHash, PoseEqual> prepared_;  // pose -> terms_ index
  std::vector<PoseTerms> terms_;
  std::vector<ParticleView> subset_;
  std::vector<double> weights_, angles_;
  std::vector<Pose2> frames_;
  std::vector<PoseCloud> clouds_;
  double before_ = 0.0, max_range_m_, ogain_;
  mapper::ScanMatcher matcher_;
};
double TrajectoryGainBits(const std::vector<ParticleView>& subset, const Pose2& planned_on,
                          const std::vector<Pose2>& poses, const SensorModel& sensor,
                          const mapper::MapperOptions& mapper,
                          const InformationGainOptions& options);

// Stachniss et al. 2005, the whole planner: the exploratory actions of ig-map plus loop-closing
// actions (places on the heaviest particle's trajectory at least loop_min_m back along it but at
// most loop_ratio of that away through the map: going there closes a loop; Stachniss, Haehnel,
// Burgard, IROS 2004, detect them on the path's topology the same way) and place-revisiting
// actions (earlier poses every revisit_spacing_m of the trajectory, in known terrain), each with
// the map term and the trajectory term: U(a) = E[dH_map] + E[dH_traj] - alpha cost(a).
std::unique_ptr<Strategy> MakeInformationGainStrategy(const InformationGainOptions& options,
                                                      double progress_timeout_s);

}  // namespace rbpf::exploration
