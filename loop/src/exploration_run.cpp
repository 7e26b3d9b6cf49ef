#include "loop/exploration_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>

#include "exploration/entropy.h"
#include "exploration/strategy_registry.h"
#include "loop/sim_navigation.h"
#include "mapper/error.h"
#include "mapper/gnuplot.h"
#include "mapper/map_io.h"
#include "mapper/settings.h"
#include "mapper/text.h"
#include "mapper/yaml_config.h"
#include "stats/statistics.h"

namespace rbpf::loop {

extern const char* const kEntropyPlotGp;  // generated from plots/entropy.gp
extern const char* const kFinalPlotGp;    // generated from plots/final.gp

using exploration::Candidate;
using exploration::CellState;
using exploration::ExplorationPlanner;
using exploration::FilterState;
using exploration::FilterUncertainty;
using exploration::GoalSupervisor;
using exploration::kMinTurnTolerance_rad;
using exploration::MakeStrategy;
using exploration::MapEntropyBitsPerM2;
using exploration::MapSnapshot;
using exploration::PoseEntropyFloor;
using exploration::RobotState;
using exploration::SensorModel;
using exploration::SensorOf;
using exploration::SupervisorOptions;
using exploration::UncertaintyOf;
using exploration::ViewOf;

namespace {

// Decision-time percentiles: 0 when no decision was timed.
double Percentile(const std::vector<double>& v, double q) {
  return v.empty() ? 0.0 : stats::Quantile(v, q);
}

}  // namespace

ExplorationRun::ExplorationRun(const sim::World& world, const mapper::MapperOptions& mapper,
                               const ExplorerOptions& options, std::uint64_t seed)
    : world_(world), options_(options), seed_(seed) {
  mapper::MapperOptions m = mapper;
  m.seed = seed;
  sim_ = std::make_unique<sim::Simulator>(world, seed);
  slam_ = std::make_unique<mapper::RbpfSlam>(m);
  options_.planner.robot_radius_m = world.options().robot.radius_m;
  // The follower keeps this far from the scans' hits: nearer, the obstacle layer blocks.
  options_.planner.obstacle_clearance_m =
      world.options().robot.radius_m + world.options().follower.scan_clearance_m;
  options_.planner.path.seed = static_cast<std::uint32_t>(seed);
  const double fov = world.options().laser.fov_rad;
  options_.ig.turn_tolerance_rad =
      fov >= 2.0 * M_PI - 1e-9
          ? M_PI
          : std::max(kMinTurnTolerance_rad, 0.5 * fov - options_.view_margin_rad);
  options_.ig.threads = m.threads;  // the mapper's threads decide too
  planner_ = std::make_unique<ExplorationPlanner>(options_.planner, MakeStrategy(options_));
  reachable_ = sim::ComputeReachable(world, world.options().start);
  // The region whose entropy is reported: the world's map, in the mapper's cells (the mapper's
  // frame is the odometry frame, which starts at the start pose in world coordinates).
  const double res = m.delta_m;
  const Eigen::Vector2d lo = world.map().origin.translation();
  const Eigen::Vector2d hi =
      lo + Eigen::Vector2d(world.width(), world.height()) * world.resolution();
  region_.min = {static_cast<int>(std::floor(lo.x() / res)),
                 static_cast<int>(std::floor(lo.y() / res))};
  region_.max = {static_cast<int>(std::ceil(hi.x() / res)) - 1,
                 static_cast<int>(std::ceil(hi.y() / res)) - 1};
}

ExplorationRun::~ExplorationRun() = default;

void ExplorationRun::WriteFrame(const Decision& d, const Pose2& robot, long number) const {
  const MapSnapshot& m = planner_->snapshot();
  if (m.width == 0) return;
  mapper::Canvas c(m.width, m.height, m.origin.x(), m.origin.y(), m.resolution);
  for (int row = 0; row < m.height; ++row)
    for (int q = 0; q < m.width; ++q) {
      const CellState st = m.At(q, row);
      const std::uint8_t g = st == CellState::kUnknown ? 180 : st == CellState::kOccupied ? 0 : 255;
      c.SetPixel(q, m.height - 1 - row, {g, g, g});
    }
  for (const auto& f : planner_->frontiers())
    for (const auto& cell : f.cells) {
      const Eigen::Vector2d p = m.Center(cell.x(), cell.y());
      c.Plot(p.x(), p.y(), {230, 0, 230});
    }
  for (const auto& rc : d.ranked) {
    const Pose2& g = rc.candidate.goal;
    c.Dot(g.x, g.y, 2, rc.usable() ? mapper::Rgb{120, 120, 120} : mapper::Rgb{220, 30, 30});
  }
  std::vector<Pose2> path;
  for (const auto& p : d.path) path.push_back({p.x(), p.y(), 0.0});
  c.Path(path, {30, 80, 230});
  if (const Candidate* b = d.best()) c.Dot(b->goal.x, b->goal.y, 3, {30, 80, 230});
  c.Dot(robot.x, robot.y, 3, {0, 170, 0});
  char name[32];
  std::snprintf(name, sizeof name, "/decision_%04ld.png", number);
  c.WritePng(frames_dir_ + name);
}

void ExplorationRun::LogDecision(const Decision& d, const std::string& reason, const Pose2& robot,
                                 long number) {
  if (!frames_dir_.empty()) WriteFrame(d, robot, number);
  record_.Decision(d, reason, robot, number, sim_->time());
}

std::vector<Pose2> ExplorationRun::BestPath() const {
  std::vector<Pose2> path;
  for (const auto* n : mapper::PathTo(slam_->best().node.get())) path.push_back(n->pose());
  return path;
}

ExplorationRun::PathPairs ExplorationRun::BestPathWithTruth() const {
  const std::vector<Pose2> est = BestPath();
  const long k = static_cast<long>(std::min(est.size(), truth_at_update_.size()));
  return {{truth_at_update_.end() - k, truth_at_update_.end()},
          {est.end() - k, est.end()},
          {update_times_.end() - k, update_times_.end()}};
}

ExplorationRun::PathFit ExplorationRun::BestPathFit() const {
  const PathPairs p = BestPathWithTruth();
  const sim::TrajectoryError err = sim::EvaluateTrajectory(p.truth, p.estimate);
  return {err.ate_rmse_m, err.world_T_estimate};
}

void ExplorationRun::RecordUpdate(const sim::SimScan& scan) {
  truth_at_update_.push_back(scan.truth);
  update_times_.push_back(sim_->time());
  consistency_.Add(sim_->time(), slam_->PoseEstimate(), slam_->CloudEstimate(), scan.truth);
  const mapper::Particle& best = slam_->best();
  last_uncertainty_ =
      UncertaintyOf(ViewOf(*slam_), region_, PoseEntropyFloor{}, &slam_->drift().History());
  const PathFit fit = BestPathFit();
  const double ate = fit.ate_rmse_m;
  last_coverage_ = sim::Coverage(world_, reachable_, best.map, fit.world_T_map);
  record_.Update(sim_->time(), sim_->robot().distance(), last_uncertainty_, last_coverage_, ate);
}

ExplorationResult ExplorationRun::Run(const std::function<void(const ProgressInfo&)>& progress) {
  const auto wall0 = std::chrono::steady_clock::now();
  const sim::WorldOptions& wo = world_.options();
  SimNavigation nav(wo.follower, wo.robot, 0.5 * world_.resolution(),
                    planner_->strategy().progress_timeout_s(), options_.ig.turn_tolerance_rad,
                    &planner_->costmap());
  ExplorationResult result;
  result.seed = seed_;
  result.strategy = options_.strategy;
  result.milestones = {{0.90}, {0.95}, {0.99}};
  GoalSupervisor::Events events;
  events.decision = [&](const Decision& d, const std::string& reason, const Pose2& robot,
                        long number) { LogDecision(d, reason, robot, number); };
  events.goal_sent = [&](const Candidate& c) {
    record_.GoalSent(c.predicted_map_gain_bits, last_uncertainty_.map_bits);
  };
  events.goal_closed = [&]() { record_.GoalClosed(last_uncertainty_.map_bits); };
  SupervisorOptions so;
  so.hysteresis = options_.hysteresis;
  so.ratio = options_.ratio;
  so.retry_rounds = options_.retry_rounds;
  GoalSupervisor supervisor(*planner_, nav, so, std::move(events));

  Pose2 est_at_update, odom_at_update, est_now;
  bool have_update = false, collided = false;
  SensorModel sensor;  // the laser, from its first scan
  const auto robot_state = [&]() { return RobotState{sim_->time(), sim_->odometry(), est_now}; };
  while (true) {
    if (stop_ && stop_->load(std::memory_order_relaxed)) {
      result.termination = Termination::kInterrupted;
      break;
    }
    if (sim_->time() >= options_.max_time_s ||
        sim_->robot().distance() >= options_.max_distance_m) {
      result.termination = Termination::kBudget;
      break;
    }
    const sim::Twist cmd =
        nav.Step({sim_->time(), sim_->odometry(), est_now, sim_->robot().velocity(), collided});
    if (const auto end = supervisor.Update(robot_state())) {
      result.termination = *end;
      break;
    }
    const sim::StepOutput out = sim_->Step(cmd);
    if (log_ && out.odometry) log_->Odometry(*out.odometry);
    if (log_ && out.scan) log_->Scan(*out.scan);
    collided = out.collided;
    const mapper::LaserScan* sensed = out.scan ? &out.scan->scan : nullptr;
    nav.Sensed(sim_->odometry(), sensed);
    supervisor.Sensed(sim_->odometry(), sensed);
    if (out.scan) {
      if (sensor.angles_rad.empty())
        sensor = SensorOf(out.scan->scan, slam_->options().max_usable_range_m);
      true_path_.push_back(out.scan->truth);
      if (slam_->AddScan(out.scan->scan)) {
        est_at_update = slam_->best().pose;
        odom_at_update = out.scan->scan.odom;
        have_update = true;
        RecordUpdate(*out.scan);
        supervisor.MapUpdated();
        if (progress) {
          const double f = std::max(sim_->time() / options_.max_time_s,
                                    sim_->robot().distance() / options_.max_distance_m);
          progress({last_coverage_, sim_->robot().distance(), sim_->time(), std::min(1.0, f),
                    supervisor.goal().goal, supervisor.has_goal()});
        }
        for (auto& m : result.milestones)
          if (m.distance_m < 0.0 && last_coverage_ >= m.coverage) {
            m.distance_m = sim_->robot().distance();
            m.time_s = sim_->time();
          }
      }
    }
    if (have_update) est_now = est_at_update * mapper::Between(odom_at_update, sim_->odometry());
    if (!have_update || !supervisor.Due()) continue;
    const FilterState filter{ViewOf(*slam_), sensor, &slam_->options()};
    if (const auto e = supervisor.Decide(slam_->best().map, robot_state(), &filter)) {
      result.termination = *e;
      break;
    }
  }
  supervisor.GoalEnded();
  if (progress) {
    progress({last_coverage_, sim_->robot().distance(), sim_->time(), 1.0, supervisor.goal().goal,
              supervisor.has_goal()});
  }
  // Final figures.
  const mapper::Particle& best = slam_->best();
  result.coverage = last_coverage_;
  result.distance_m = sim_->robot().distance();
  result.time_s = sim_->time();
  result.decisions = supervisor.decisions();
  result.collisions = sim_->robot().collisions();
  result.escapes = supervisor.escapes();
  result.frontiers_left = planner_->frontiers().size();
  for (const auto& f : planner_->frontiers()) result.frontiers_tried += f.tried();
  const PathFit fit = BestPathFit();
  result.ate_rmse_m = fit.ate_rmse_m;
  result.map_accuracy = sim::ScoreMap(world_, reachable_, best.map, fit.world_T_map).accuracy;
  const FilterUncertainty u =
      UncertaintyOf(ViewOf(*slam_), region_, PoseEntropyFloor{}, &slam_->drift().History());
  result.map_entropy_bits = u.map_bits;
  result.map_entropy_bits_per_m2 =
      MapEntropyBitsPerM2(u.map_bits, region_, slam_->options().delta_m);
  result.trajectory_entropy_bits = u.trajectory_bits;
  result.joint_entropy_bits = u.joint_bits;
  result.consistency = consistency_.Report();
  result.gain_pairs = record_.gains().size();
  result.gain_rank_correlation = stats::SpearmanCorrelation(record_.gains());
  result.decision_time_p50_s = Percentile(supervisor.decision_seconds(), 0.5);
  result.decision_time_p95_s = Percentile(supervisor.decision_seconds(), 0.95);
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return result;
}

namespace {

using mapper::GnuplotString;

// Runs a plot script quietly; true when `png` was written.
bool RunGnuplot(const std::string& script, const std::string& tmp, const std::string& png) {
  return mapper::RunGnuplot(script, tmp, png, /*show_messages=*/false).empty();
}

// entropy.png from entropy.csv (plots/entropy.gp): map entropy and coverage against the distance
// travelled.
bool PlotEntropy(const std::string& dir, const std::string& title) {
  const std::string tmp = dir + "/.entropy.png.tmp";
  return RunGnuplot("out = " + GnuplotString(tmp) +
                        "\ndata = " + GnuplotString(dir + "/entropy.csv") +
                        "\ntitle = " + GnuplotString(title) + "\n" + kEntropyPlotGp,
                    tmp, dir + "/entropy.png");
}

// final.png (plots/final.gp): the drawn map `map_png` framed with metres, a title and a legend.
bool PlotFinal(const std::string& dir, const std::string& map_png, const mapper::GridImage& image,
               const std::string& title) {
  const std::string tmp = dir + "/.final.png.tmp";
  // About 720 pixels of plot width beside the legend; the height keeps the map's aspect.
  const int th = std::clamp(140 + 720 * image.height / std::max(1, image.width), 300, 1400);
  char vars[256];
  std::snprintf(vars, sizeof vars,
                "x0 = %.6f\ny0 = %.6f\nres = %.6f\nw = %d\nh = %d\ntw = 1100\n"
                "th = %d\n",
                image.origin_x, image.origin_y, image.resolution, image.width, image.height, th);
  return RunGnuplot("out = " + GnuplotString(tmp) + "\nimage = " + GnuplotString(map_png) +
                        "\ntitle = " + GnuplotString(title) + "\n" + vars + kFinalPlotGp,
                    tmp, dir + "/final.png");
}

}  // namespace

void ExplorationRun::RecordLog(const std::vector<std::string>& header) {
  log_ = std::make_unique<sim::CarmenLogWriter>(world_.options().laser, header);
}

bool ExplorationRun::Write(const std::string& dir, const ExplorationResult& r) const {
  mapper::WriteFileAtomic(dir + "/summary.json", SummaryJson(r));
  mapper::WriteFileAtomic(dir + "/entropy.csv", record_.entropy_csv());
  mapper::WriteFileAtomic(dir + "/decisions.jsonl", record_.decisions_jsonl());
  mapper::WriteFileAtomic(dir + "/consistency.csv", consistency_.Csv());
  // trajectory.tum: the best particle's path, one pose per mapper update, in the frame of its
  // map (map.yaml's); truth.tum: the true poses at the same updates, in the world's frame
  // (TUM: timestamp tx ty tz qx qy qz qw, docs/formats.md §2.2). `evo_ape tum truth.tum
  // trajectory.tum -a` aligns them as summary.json's ate_rmse_m does.
  {
    const PathPairs p = BestPathWithTruth();
    mapper::WriteFileAtomic(dir + "/trajectory.tum",
                            TumText("# timestamp tx ty tz qx qy qz qw (best particle, map frame)",
                                    p.times_s, p.estimate));
    mapper::WriteFileAtomic(
        dir + "/truth.tum",
        TumText("# timestamp tx ty tz qx qy qz qw (true pose, world frame)", p.times_s, p.truth));
  }
  if (log_) {
    mapper::WriteFileAtomic(dir + "/log.clf", log_->text());
    mapper::WriteFileAtomic(dir + "/truth.txt", log_->truth_text());
  }
  const mapper::Particle& best = slam_->best();
  const mapper::GridImage image = mapper::RasterizeTrinary(best.map, 10);
  mapper::WriteMapServer(image, dir, "map");
  // final.png: the map, the true path (blue), the best particle's path (red), the particles'
  // poses (orange), the remaining frontiers (magenta).
  mapper::Canvas canvas = mapper::CanvasFrom(image);
  canvas.Path(true_path_, {40, 90, 230});
  canvas.Path(BestPath(), {220, 30, 30});
  for (const auto& f : planner_->frontiers())
    for (const auto& c : f.cells) {
      const Eigen::Vector2d p = planner_->snapshot().Center(c.x(), c.y());
      canvas.Plot(p.x(), p.y(), {230, 0, 230});
    }
  for (const auto& p : slam_->particles()) canvas.Dot(p.pose.x, p.pose.y, 1, {255, 140, 0});
  const std::string world =
      std::filesystem::path(world_.options().map_yaml).parent_path().filename();
  char outcome[160];
  std::snprintf(outcome, sizeof outcome, ": %s, coverage %.3f after %.0f m, ATE %.3f m",
                ToString(r.termination), r.coverage, r.distance_m, r.ate_rmse_m);
  const std::string title =
      world + ", " + r.strategy + ", seed " + std::to_string(r.seed) + outcome;
  // Framed by gnuplot where it is installed; else the drawing itself.
  const std::string drawn = dir + "/.final_map.png";
  canvas.WritePng(drawn);
  const bool gnuplot = mapper::HaveGnuplot();
  if (!gnuplot || !PlotFinal(dir, drawn, image, title))
    std::rename(drawn.c_str(), (dir + "/final.png").c_str());
  std::remove(drawn.c_str());
  if (!gnuplot) return false;
  const std::string run = world + ", " + r.strategy + ", seed " + std::to_string(r.seed);
  const bool nees = mapper::PlotNees(dir + "/consistency.csv", dir + "/nees.png",
                                     run + ": pose error against truth")
                        .empty();
  return PlotEntropy(dir, title) && nees;
}

}  // namespace rbpf::loop
