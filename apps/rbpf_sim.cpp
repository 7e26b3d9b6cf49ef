// rbpf-sim: drives the simulated robot along a scripted route and writes a CARMEN log with
// ground truth, the true path, and a picture.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

#include "cli.h"
#include "mapper/error.h"
#include "mapper/json.h"
#include "mapper/map_io.h"
#include "mapper/output_dir.h"
#include "mapper/text.h"
#include "sim/carmen_writer.h"
#include "sim/metrics.h"
#include "sim/render.h"
#include "sim/simulator.h"
#ifdef RBPF_HAVE_ROSBAG
#include "ros_io/bag.h"
#endif

namespace {

using namespace rbpf;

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
  const auto app = apps::NewApp(
      "rbpf-sim",
      "Drives the simulated robot along the route's waypoints (pure pursuit on the true pose) and "
      "writes into DIR: log.clf (CARMEN: ODOM, FLASER or ROBOTLASER1, TRUEPOS), truth.txt and "
      "odometry.txt (timestamp x y theta per scan), world.png (true path blue, odometry red), "
      "summary.json, manifest.txt; with --bag also log.bag (ROS 1: /scan, /odom, /tf, /tf_static).",
      "World keys: sim/config/world_default.yaml, then the world file, then --set. Exit codes: 0 "
      "route reached, 3 blocked, stuck or out of time, 2 bad input.");
  std::string world_path, route_path, out_arg, seed_text;
  std::vector<std::string> sets;
  bool print_config = false;
  app->add_option("--world", world_path, "world file (worlds/<name>/world.yaml)")->required();
  app->add_option("--route", route_path, "route file (waypoints to drive)");
  app->add_option("--out", out_arg, "output folder (its outputs replaced all at once)");
  app->add_option("--seed", seed_text, "seed of the noise (default: the world's seed)");
  app->add_option("--set", sets, "KEY=VALUE over the world (repeatable; e.g. laser.noise=0.02)")
      ->expected(1)
      ->take_all();
  bool write_bag = false;
  app->add_flag("--bag", write_bag,
                "also write log.bag, the same scans and odometry as a ROS 1 bag (/scan, /odom, "
                "/tf, /tf_static)");
  app->add_flag("--print-config", print_config, "print the merged world settings and exit");
  if (!apps::ParseCommandLine(*app, argc, argv)) return 0;
  if (print_config) {
    std::string yaml;
    sim::LoadWorldOptions(world_path, sets, &yaml);
    std::cout << "# rbpf-sim: sim/config/world_default.yaml, then the world file, then --set\n"
              << yaml;
    return 0;
  }
  if (route_path.empty() || out_arg.empty())
    throw mapper::InputError("usage: --route and --out are required (see --help)");
  const sim::World world = sim::LoadWorld(world_path, sets);
  const sim::Route route = sim::LoadRoute(route_path, world);
  std::uint64_t seed = world.options().seed;
  if (!seed_text.empty()) seed = apps::ParseSeed(seed_text);
  std::vector<std::string> outputs = {"log.clf", "truth.txt", "odometry.txt", "world.png",
                                      "summary.json"};
  if (write_bag) outputs.push_back("log.bag");
#ifndef RBPF_HAVE_ROSBAG
  if (write_bag)
    throw mapper::InputError(
        "--bag: this build has no ROS bag support (install librosbag-dev, libsensor-msgs-dev, "
        "libnav-msgs-dev and libtf2-msgs-dev, and build again)");
#endif
  mapper::OutputDir out_dir(out_arg, outputs);
  const std::string out = out_dir.staging();
#ifdef RBPF_HAVE_ROSBAG
  std::unique_ptr<ros_io::BagWriter> bag;
  if (write_bag) bag = std::make_unique<ros_io::BagWriter>(out + "/log.bag");
#endif

  double route_len = (route.waypoints.front() - world.options().start.translation()).norm();
  for (size_t i = 1; i < route.waypoints.size(); ++i)
    route_len += (route.waypoints[i] - route.waypoints[i - 1]).norm();
  const double expected_s = route_len / (0.8 * world.options().robot.max_speed);

  sim::CarmenLogWriter log(world.options().laser,
                           {"written by rbpf-sim: world " + world_path + ", route " + route_path +
                            ", seed " + std::to_string(seed)});
  std::vector<std::string> stamps;
  std::vector<mapper::Pose2> truth, odom;
  apps::Progress progress("rbpf-sim");
  const auto t0 = std::chrono::steady_clock::now();
  sim::Simulator simulator(world, seed);
  const sim::RouteResult result = sim::RunRoute(
      simulator, route, [&](const sim::OdometrySample& o) { log.Odometry(o); },
      [&](const sim::SimScan& s) {
        log.Scan(s);
#ifdef RBPF_HAVE_ROSBAG
        if (bag) {
          // The log's beam angles, so that both recordings read as the same scans.
          mapper::LaserScan as_logged = s.scan;
          as_logged.angles_rad = log.logged_angles();
          bag->Write(as_logged, world.options().laser.max_range_m);
        }
#endif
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
#ifdef RBPF_HAVE_ROSBAG
  if (bag) bag->Close();
#endif
  mapper::WriteFileAtomic(out + "/truth.txt", log.truth_text());
  mapper::WriteFileAtomic(out + "/odometry.txt", PosesText(stamps, odom));
  sim::WriteWorldPng(world, {{odom, {220, 40, 40}}, {truth, {30, 90, 230}}}, out + "/world.png");
  const std::string status = result.timed_out ? "timeout" : sim::ToString(result.status);
  mapper::Json json;
  json["status"] = status;
  json["seed"] = seed;
  json["scans"] = result.scans;
  json["sim_time_s"] = result.time_s;
  json["distance_m"] = result.distance_m;
  json["collisions"] = result.collisions;
  json["odometry_ate_rmse_m"] = odo.ate_rmse_m;
  json["odometry_ate_first_pose_rmse_m"] = odo.ate_first_pose_rmse_m;
  json["odometry_rpe_trans_per_m"] = odo.rpe_trans_per_m;
  json["odometry_rpe_rot_deg_per_m"] = odo.rpe_rot_deg_per_m;
  json["wall_s"] = wall_s;
  json["sim_seconds_per_wall_second"] = wall_s > 0 ? result.time_s / wall_s : 0.0;
  mapper::WriteFileAtomic(out + "/summary.json", mapper::WriteJson(json) + "\n");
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
