#include "exploration/planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace rbpf::exploration {

namespace {
// A set-aside goal returns when at least this many cells around it changed from unknown to
// known (or back): a single new cell is noise, not a new view.
constexpr long kChangedCells = 20;
// The places the robot has been (one per metre) are kept up to kMaxVisited, the older half
// dropped when it is reached.
constexpr size_t kMaxVisited = 4000;
// Each path planning attempt gets its own OMPL seed from the run's seed, the decision and the
// attempt, mixed by two primes so that neighbouring decisions get unrelated streams.
constexpr std::uint32_t kSeedPrimeRun = 7919u, kSeedPrimeDecision = 104729u;

// Appends p when it is at least 1 m from the last point kept.
void AppendSpaced(std::vector<Eigen::Vector2d>& points, const Eigen::Vector2d& p) {
  if (points.empty() || (points.back() - p).norm() >= 1.0) points.push_back(p);
}

// Fewer than half of the places the robot has been (those more than 1 m from it, with a
// traversable cell within 0.2 m; at least 5 of them) are reachable from where it stands.
bool CutOff(const Costmap& costmap, const MapSnapshot& snapshot, const Wavefront& wf,
            const std::vector<Eigen::Vector2d>& been, const Eigen::Vector2d& robot) {
  size_t considered = 0, reached = 0;
  for (const Eigen::Vector2d& p : been) {
    if ((p - robot).norm() < 1.0) continue;
    const Eigen::Vector2i c = NearestTraversable(costmap, snapshot.CellOf(p), 4);
    if (c.x() < 0) continue;
    ++considered;
    reached += std::isfinite(wf.Cost(c.x(), c.y()));
  }
  return considered >= 5 && 2 * reached < considered;
}
}  // namespace

std::string RankedCandidate::RejectionText() const {
  switch (rejected) {
    case Rejection::kNone:
      return "";
    case Rejection::kSetAside:
      return "set-aside: " + set_aside_why;
    case Rejection::kNoExactPath:
      return "no-exact-path";
  }
  return "?";
}

const char* ToString(DecisionStatus s) {
  switch (s) {
    case DecisionStatus::kGoal:
      return "goal";
    case DecisionStatus::kComplete:
      return "complete";
    case DecisionStatus::kNoReachableGoal:
      return "no-reachable-goal";
  }
  return "?";
}

ExplorationPlanner::ExplorationPlanner(const PlannerConfig& config,
                                       std::unique_ptr<Strategy> strategy)
    : config_(config), strategy_(std::move(strategy)) {}

long ExplorationPlanner::KnownAround(const Eigen::Vector2d& p) const {
  const int half =
      static_cast<int>(std::ceil(0.5 * config_.set_aside_window_m / snapshot_.resolution));
  const Eigen::Vector2i c = snapshot_.CellOf(p);
  long known = 0;
  for (int r = c.y() - half; r <= c.y() + half; ++r)
    for (int q = c.x() - half; q <= c.x() + half; ++q)
      known += snapshot_.At(q, r) != CellState::kUnknown;
  return known;
}

void ExplorationPlanner::SetAside(const Eigen::Vector2d& goal, const std::string& why) {
  set_aside_.push_back({goal, KnownAround(goal), why});
}

size_t ExplorationPlanner::ForgetFailures() {
  const size_t before = set_aside_.size();
  set_aside_.erase(std::remove_if(set_aside_.begin(), set_aside_.end(),
                                  [](const SetAsideGoal& g) { return g.why != "succeeded"; }),
                   set_aside_.end());
  return before - set_aside_.size();
}

Decision ExplorationPlanner::Decide(const mapper::OccupancyGrid& map, const Pose2& robot,
                                    bool plan_path, const FilterState* filter) {
  const auto t0 = std::chrono::steady_clock::now();
  ++decisions_;
  Decision d;
  snapshot_ = SnapshotOf(map);
  costmap_ = InflatedCostmap(snapshot_, config_.robot_radius_m, config_.safety_margin_m, obstacles_,
                             config_.obstacle_clearance_m);
  frontiers_.clear();
  bool source_ok = true, boxed_in = false;
  if (snapshot_.width > 0) {
    const Eigen::Vector2d rp = robot.translation();
    const Eigen::Vector2i source = NearestTraversable(costmap_, snapshot_.CellOf(rp), 10);
    source_ok = source.x() >= 0;
    const Wavefront wf = ComputeWavefront(costmap_, source);
    AppendSpaced(visited_, rp);
    if (visited_.size() > kMaxVisited)
      visited_.erase(visited_.begin(), visited_.begin() + kMaxVisited / 2);
    // Goals set aside come back when the map around them has changed.
    set_aside_.erase(std::remove_if(set_aside_.begin(), set_aside_.end(),
                                    [&](const SetAsideGoal& g) {
                                      return std::abs(KnownAround(g.goal) - g.known) >=
                                             kChangedCells;
                                    }),
                     set_aside_.end());
    std::vector<Eigen::Vector2d> excluded;
    for (const auto& g : set_aside_) excluded.push_back(g.goal);
    // A frontier whose goal was set aside is served from another goal cell when it has one.
    frontiers_ = FindFrontiers(wf, rp, config_.frontier, excluded);
    d.frontiers = frontiers_.size();
    for (const auto& f : frontiers_) d.reachable_frontiers += f.reachable();
    const DecisionInput input{&snapshot_, &costmap_, &wf, &frontiers_, robot, filter, !plan_path};
    std::vector<Candidate> candidates = strategy_->Candidates(input);
    std::stable_sort(candidates.begin(), candidates.end(),
                     [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
    int attempts = 0;
    for (auto& c : candidates) {
      RankedCandidate rc{std::move(c), Rejection::kNone, ""};
      const Eigen::Vector2d goal = rc.candidate.goal.translation();
      for (const auto& g : set_aside_)
        if ((g.goal - goal).norm() < 0.5) {
          rc.rejected = Rejection::kSetAside;
          rc.set_aside_why = g.why;
        }
      if (rc.usable() && d.chosen < 0) {
        if (!plan_path) {
          d.chosen = static_cast<int>(d.ranked.size());
        } else if (attempts < config_.path_attempts && source.x() >= 0) {
          ++attempts;
          PathPlannerOptions po = config_.path;
          po.seed = config_.path.seed * kSeedPrimeRun + decisions_ * kSeedPrimeDecision +
                    static_cast<std::uint32_t>(attempts);
          const Eigen::Vector2d start = snapshot_.Center(source.x(), source.y());
          const Eigen::Vector2i gc = snapshot_.CellOf(goal);
          auto path = PlanPath(costmap_, start, goal, po, wf.PathTo(gc.x(), gc.y()));
          if (path) {
            if ((start - rp).norm() > 1e-9) path->insert(path->begin(), rp);
            d.path = std::move(*path);
            d.chosen = static_cast<int>(d.ranked.size());
          } else {
            rc.rejected = Rejection::kNoExactPath;
            set_aside_.push_back({goal, KnownAround(goal), "no-exact-path"});
          }
        }
      }
      d.ranked.push_back(std::move(rc));
    }
    // Nothing to go to although frontiers remain: if the map alone, without what the scans see
    // around the robot now, lets it reach one, the robot is boxed in by the obstacle layer where
    // it stands (beside furniture, the hits' cells block every way out), which says nothing
    // about what is left to explore.
    if (d.chosen < 0 && !obstacles_.empty() && !frontiers_.empty()) {
      const Costmap bare =
          InflatedCostmap(snapshot_, config_.robot_radius_m, config_.safety_margin_m);
      const Eigen::Vector2i from = NearestTraversable(bare, snapshot_.CellOf(rp), 10);
      if (from.x() >= 0)
        for (const auto& f :
             FindFrontiers(ComputeWavefront(bare, from), rp, config_.frontier, excluded))
          boxed_in = boxed_in || f.reachable();
    }
    // Cut off from where it came from: the path of the particle whose map this is (in that
    // map's own frame); without the filter, the robot positions of the decisions.
    if (d.chosen < 0 && !frontiers_.empty() && !boxed_in) {
      const ParticleView* own = nullptr;
      if (filter)
        for (const ParticleView& pv : filter->particles)
          if (pv.map == &map) own = &pv;
      std::vector<Eigen::Vector2d> been;
      if (own && own->node) {
        for (const mapper::TrajectoryNode* n = own->node; n; n = n->parent().get())
          AppendSpaced(been, n->pose().translation());
      } else {
        been = visited_;
      }
      d.cut_off = CutOff(costmap_, snapshot_, wf, been, rp);
    }
  }
  // Complete only when no frontier is left that a goal could serve: frontiers whose goals are
  // all set aside mean "no reachable goal now", not "explored".
  bool set_aside_only = false;
  for (const auto& f : frontiers_) {
    set_aside_only = set_aside_only || f.goals_set_aside;
    d.frontiers_tried += f.tried();
  }
  d.placed = (snapshot_.width == 0 || source_ok) && !boxed_in && !d.cut_off;
  // No cell near the robot to start the wavefront from, boxed in or cut off: nothing is
  // reachable from here, which says nothing about what is left to explore.
  if (!d.placed) set_aside_only = true;
  if (d.chosen >= 0)
    d.status = DecisionStatus::kGoal;
  else if (d.ranked.empty() && !set_aside_only)
    d.status = DecisionStatus::kComplete;
  else
    d.status = DecisionStatus::kNoReachableGoal;
  d.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return d;
}

}  // namespace rbpf::exploration
