// rbpf-sim: drives the simulated robot along a scripted route and writes a CARMEN log with
// ground truth, the true path, and a picture.
#include <chrono>
#include <cstdio>
#include <iostream>

#include "cli.h"
#include "mapper/error.h"
#include "mapper/map_io.h"
#include "mapper/output_dir.h"
#include "mapper/text.h"
#include "sim/carmen_writer.h"
#include "sim/metrics.h"
#include "sim/render.h"
#include "sim/simulator.h"

namespace {

using namespace rbpf;

constexpr const char* kUsage =
    "usage: rbpf-sim --world W.yaml --route ROUTE.yaml [--seed S] [--set KEY=VALUE]... --out DIR\n"
    "Drives the simulated robot along the route's waypoints (pure pursuit on the true pose) and\n"
    "writes into DIR: log.clf (CARMEN: ODOM, FLASER or ROBOTLASER1, TRUEPOS), truth.txt and\n"
    "odometry.txt (timestamp x y theta per scan), world.png (true path blue, odometry red),\n"
    "summary.json. World keys: sim/config/world_default.yaml; --set overrides any of them.\n";

std::string Fmt(double v) { return mapper::JsonNumber(v); }

std::string PosesText(const std::vector<std::string>& stamps, const std::vector<mapper::Pose2>& p) {
  std::string s;
  char b[128];
  for (size_t i = 0; i < p.size(); ++i) {
    std::snprintf(b, sizeof b, " %.6f %.6f %.6f\n", p[i].x, p[i].y, p[i].theta);
    s += stamps[i] + b;
  }
  return s;
}

int Run(int argc, char** argv) {
  const apps::Args args(argc, argv, {"--world", "--route", "--seed", "--set", "--out"},
                        {"--help", "-h"});
  if (args.Has("--help") || args.Has("-h")) {
    std::cout << kUsage;
    return 0;
  }
  if (!args.Has("--world") || !args.Has("--route") || !args.Has("--out"))
    throw mapper::InputError(std::string("usage: --world, --route and --out are required\n") +
                             kUsage);
  const sim::World world = sim::LoadWorld(args.Get("--world"), args.GetAll("--set"));
  const sim::Route route = sim::LoadRoute(args.Get("--route"), world);
  std::uint64_t seed = world.options().seed;
  if (args.Has("--seed")) seed = apps::ParseSeed(args.Get("--seed"));
  mapper::OutputDir out_dir(args.Get("--out"),
                            {"log.clf", "truth.txt", "odometry.txt", "world.png", "summary.json"});
  const std::string out = out_dir.staging();

  double route_len = (route.waypoints.front() - world.options().start.translation()).norm();
  for (size_t i = 1; i < route.waypoints.size(); ++i)
    route_len += (route.waypoints[i] - route.waypoints[i - 1]).norm();
  const double expected_s = route_len / (0.8 * world.options().robot.max_speed);

  sim::CarmenLogWriter log(world.options().laser,
                           {"written by rbpf-sim: world " + args.Get("--world") + ", route " +
                            args.Get("--route") + ", seed " + std::to_string(seed)});
  std::vector<std::string> stamps;
  std::vector<mapper::Pose2> truth, odom;
  apps::Progress progress("rbpf-sim");
  const auto t0 = std::chrono::steady_clock::now();
  sim::Simulator simulator(world, seed);
  const sim::RouteResult result = sim::RunRoute(
      simulator, route, [&](const sim::OdometrySample& o) { log.Odometry(o); },
      [&](const sim::SimScan& s) {
        log.Scan(s);
        stamps.push_back(s.scan.timestamp_text);
        truth.push_back(s.truth);
        odom.push_back(s.scan.odom);
        progress.Update(std::min(1.0, s.scan.timestamp_s / expected_s),
                        "t " + Fmt(s.scan.timestamp_s) + " s");
      });
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  progress.Finish();

  const sim::TrajectoryError odo = sim::EvaluateTrajectory(truth, odom);
  mapper::WriteFileAtomic(out + "/log.clf", log.text());
  mapper::WriteFileAtomic(out + "/truth.txt", log.truth_text());
  mapper::WriteFileAtomic(out + "/odometry.txt", PosesText(stamps, odom));
  sim::WriteWorldPng(world, {{odom, {220, 40, 40}}, {truth, {30, 90, 230}}}, out + "/world.png");
  const std::string status = result.timed_out ? "timeout" : sim::ToString(result.status);
  const std::string json =
      "{\"status\": \"" + status + "\", \"seed\": " + std::to_string(seed) +
      ", \"scans\": " + std::to_string(result.scans) + ", \"sim_time_s\": " + Fmt(result.time_s) +
      ", \"distance_m\": " + Fmt(result.distance_m) +
      ", \"collisions\": " + std::to_string(result.collisions) +
      ", \"odometry_ate_rmse_m\": " + Fmt(odo.ate_rmse_m) +
      ", \"odometry_ate_first_pose_rmse_m\": " + Fmt(odo.ate_first_pose_rmse_m) +
      ", \"odometry_rpe_trans_per_m\": " + Fmt(odo.rpe_trans_per_m) +
      ", \"odometry_rpe_rot_deg_per_m\": " + Fmt(odo.rpe_rot_deg_per_m) +
      ", \"wall_s\": " + Fmt(wall_s) +
      ", \"sim_seconds_per_wall_second\": " + Fmt(wall_s > 0 ? result.time_s / wall_s : 0.0) +
      "}\n";
  mapper::WriteFileAtomic(out + "/summary.json", json);
  out_dir.Commit();
  std::printf("route %s after %.1f s, %.1f m, %zu scans, %ld collisions\n", status.c_str(),
              result.time_s, result.distance_m, result.scans, result.collisions);
  std::printf(
      "raw odometry: ATE %.3f m (first-pose aligned %.3f m), RPE %.2f %% and %.2f deg per m\n",
      odo.ate_rmse_m, odo.ate_first_pose_rmse_m, 100.0 * odo.rpe_trans_per_m,
      odo.rpe_rot_deg_per_m);
  std::printf("simulated %.1f s in %.3f s wall (%.0fx real time)\n", result.time_s, wall_s,
              wall_s > 0 ? result.time_s / wall_s : 0.0);
  return result.timed_out || result.status != sim::FollowStatus::kReached ? 3 : 0;
}

}  // namespace

int main(int argc, char** argv) { return rbpf::apps::RunMain("rbpf-sim", Run, argc, argv); }
