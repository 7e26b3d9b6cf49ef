// rbpf-slam: runs the RBPF mapper over a CARMEN log and writes map, trajectory and figures.
#include <malloc.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

#include "cli.h"
#include "mapper/carmen_log.h"
#include "mapper/consistency.h"
#include "mapper/error.h"
#include "mapper/json.h"
#include "mapper/laser_odometry.h"
#include "mapper/map_io.h"
#include "mapper/options.h"
#include "mapper/output_dir.h"
#include "mapper/rbpf.h"
#include "mapper/relations.h"
#include "mapper/text.h"
#ifdef RBPF_HAVE_ROSBAG
#include "ros_io/bag.h"
#endif

namespace {

using namespace rbpf;
using mapper::Pose2;

struct ScanRecord {
  std::string timestamp;
  double timestamp_s;
  Pose2 odom;
  int step;  // filter update that processed it, -1 if not processed
};

// The filter's pose estimate at an update, for --truth.
struct UpdateEstimate {
  double timestamp_s;
  std::string timestamp_text;
  std::size_t line;  // in the log (0 for a bag)
  mapper::PoseGaussian estimate;
  mapper::PoseGaussian cloud;  // the particle cloud's own Gaussian
};

// The estimates against the truth file: every processed scan must have its true pose there.
mapper::ConsistencyTrack ScoreAgainstTruth(const std::vector<UpdateEstimate>& estimates,
                                           const std::vector<mapper::TimedPose>& truth,
                                           const std::string& truth_path,
                                           const std::string& input) {
  const mapper::TrajectoryIndex index(truth);
  mapper::ConsistencyTrack track;
  for (const UpdateEstimate& u : estimates) {
    const mapper::TimedPose* t = index.Find(u.timestamp_s);
    if (!t)
      throw mapper::InputError(
          truth_path + ": no pose at timestamp " + u.timestamp_text + " (the scan at " + input +
          (u.line ? ":" + std::to_string(u.line) : std::string()) +
          "); the truth file must have a pose for every scan, as rbpf-sim's truth.txt has");
    track.Add(u.timestamp_s, u.estimate, u.cloud, t->pose);
  }
  return track;
}

int Run(int argc, char** argv) {
  const mapper::MapperOptions defaults = mapper::LoadMapperOptions("", {});
  const auto app = apps::NewApp(
      "rbpf-slam",
      "Runs the RBPF grid mapper (Grisetti et al. 2007) over a CARMEN log (FLASER / ROBOTLASER1 "
      "+ ODOM) or a ROS 1 bag (sensor_msgs/LaserScan + nav_msgs/Odometry or tf). Writes into DIR: "
      "map.pgm + map.yaml (ROS map_server), map.png (map and "
      "trajectory), map.bt (OctoMap), trajectory.txt (timestamp x y theta, one line per scan), "
      "stats.json, manifest.txt; with --truth also consistency.csv and nees.png; with --relations "
      "the relation error and NEES in stats.json.",
      "Settings: every key and its default in mapper/config/default.yaml; --config and each "
      "--set override them in that order. Exit codes: 0 done, 2 bad input.");
  std::string log, bag, config, out_arg, particles, seed, threads, truth_path, relations_path;
  std::string scan_topic = "/scan", odom_topic = "/odom", odom_frame = "odom",
              base_frame = "base_link";
  std::vector<std::string> sets;
  bool strict = false, print_config = false;
  CLI::Option* log_opt = app->add_option("--log", log, "CARMEN log to map");
  CLI::Option* bag_opt = app->add_option("--bag", bag, "ROS 1 bag to map (instead of --log)");
  log_opt->excludes(bag_opt);
  app->add_option("--scan-topic", scan_topic,
                  "the bag's sensor_msgs/LaserScan topic (default /scan)");
  app->add_option("--odom-topic", odom_topic,
                  "the bag's nav_msgs/Odometry topic, or tf: the transform --odom-frame -> "
                  "--base-frame on /tf (default /odom)");
  app->add_option("--odom-frame", odom_frame, "odometry frame (default odom)");
  app->add_option("--base-frame", base_frame, "robot frame (default base_link)");
  app->add_option(
      "--truth", truth_path,
      "true poses (timestamp x y theta per scan: rbpf-sim's truth.txt): stats.json then "
      "scores the filter's stated uncertainty against its real error (NEES)");
  app->add_option(
      "--relations", relations_path,
      "reference relations (Kuemmerle et al. 2009) of a real log: stats.json then gives their "
      "error and scores the drift covariance's relative poses against it (relation NEES)");
  app->add_option("--out", out_arg, "output folder (its outputs replaced all at once)");
  app->add_option("--config", config, "YAML file over the defaults");
  app->add_option("--set", sets, "KEY=VALUE over the config (repeatable; e.g. maxRange=49.9)")
      ->expected(1)
      ->take_all();
  app->add_option("--particles", particles,
                  "particles (default " + std::to_string(defaults.particles) + ")");
  app->add_option("--seed", seed, "seed (default " + std::to_string(defaults.seed) + ")");
  app->add_option("--threads", threads, "filter threads (default 0: the cores)");
  app->add_flag("--strict", strict, "a malformed log line is an error, not skipped");
  app->add_flag("--print-config", print_config, "print the merged settings as YAML and exit");
  if (!apps::ParseCommandLine(*app, argc, argv)) return 0;
  if (particles.size()) sets.push_back("particles=" + particles);
  if (seed.size()) sets.push_back("seed=" + seed);
  if (threads.size()) sets.push_back("threads=" + threads);
  std::string merged;
  const mapper::MapperOptions options = mapper::LoadMapperOptions({}, config, sets, &merged);
  if (print_config) {
    std::cout << "# rbpf-slam: mapper/config/default.yaml, then --config, then --set\n" << merged;
    return 0;
  }
  if (out_arg.empty()) throw mapper::InputError("usage: --out is required (see --help)");
  if (log.empty() == bag.empty())
    throw mapper::InputError("usage: one of --log and --bag is required (see --help)");
  const std::string input = log.empty() ? bag : log;
  // The truth is read before the filter runs: a bad file fails at once.
  const std::vector<mapper::TimedPose> truth =
      truth_path.empty() ? std::vector<mapper::TimedPose>{} : mapper::ReadTrajectory(truth_path);
  const std::vector<mapper::Relation> relations = relations_path.empty()
                                                      ? std::vector<mapper::Relation>{}
                                                      : mapper::ReadRelations(relations_path);
  std::unique_ptr<mapper::ScanSource> source;
  if (!log.empty()) {
    source = std::make_unique<mapper::CarmenReader>(
        log, mapper::CarmenReaderOptions{options.beam_angles, options.laser_offset_m, strict,
                                         options.max_odometry_step_m});
  } else {
#ifdef RBPF_HAVE_ROSBAG
    ros_io::BagReaderOptions bo;
    bo.topics.scan = scan_topic;
    bo.topics.odom = odom_topic;
    bo.topics.odom_frame = odom_frame;
    bo.topics.base_frame = base_frame;
    bo.strict = strict;
    bo.max_odometry_step_m = options.max_odometry_step_m;
    source = std::make_unique<ros_io::BagReader>(bag, bo);
#else
    throw mapper::InputError(bag +
                             ": this build has no ROS bag support (install librosbag-dev, "
                             "libsensor-msgs-dev, libnav-msgs-dev and libtf2-msgs-dev, and build "
                             "again)");
#endif
  }
  mapper::ScanSource& reader = *source;
  // The output folder is checked (and its staging folder made) before the filter runs; every
  // output goes there and moves into --out together at the end.
  mapper::OutputDir out_dir(out_arg, {"map.pgm", "map.yaml", "map.png", "map.bt", "trajectory.txt",
                                      "stats.json", "consistency.csv", "nees.png"});
  const std::string out = out_dir.staging();

  const auto t0 = std::chrono::steady_clock::now();
  auto slam_ptr = std::make_unique<mapper::RbpfSlam>(options);
  mapper::RbpfSlam& slam = *slam_ptr;
  std::vector<ScanRecord> records;
  std::vector<UpdateEstimate> estimates;
  double t_min = 0.0, t_max = 0.0;
  apps::Progress progress("rbpf-slam");

  // A reader thread parses the log and runs the laser odometry (which needs no filter state)
  // ahead of the filter; the filter takes the scans in order, so the output is the same as
  // with a single thread.
  struct Item {
    mapper::LaserScan scan;
    Pose2 laser_odometry;
  };
  apps::BoundedQueue<Item> queue(256);
  std::atomic<double> fraction{0.0};
  std::exception_ptr reader_error;
  std::thread reader_thread([&] {
    try {
      mapper::LaserOdometry odometry(options);
      size_t n = 0;
      while (auto scan = reader.Next()) {
        const Pose2 lo = options.odometry_correction.enabled ? odometry.Track(*scan) : Pose2{};
        if (++n % 32 == 0) fraction = reader.Fraction();
        queue.Push({std::move(*scan), lo});
      }
    } catch (...) {
      reader_error = std::current_exception();
    }
    queue.Close();
  });
  while (auto item = queue.Pop()) {
    const mapper::LaserScan& scan = item->scan;
    if (records.empty()) t_min = t_max = scan.timestamp_s;
    t_min = std::min(t_min, scan.timestamp_s);
    t_max = std::max(t_max, scan.timestamp_s);
    const int step = static_cast<int>(slam.stats().updates);
    const bool processed = slam.AddScan(scan, item->laser_odometry);
    records.push_back({scan.timestamp_text, scan.timestamp_s, scan.odom, processed ? step : -1});
    if (processed && !truth_path.empty())
      estimates.push_back({scan.timestamp_s, scan.timestamp_text, scan.line, slam.PoseEstimate(),
                           slam.CloudEstimate()});
    if (records.size() % 32 == 0)
      progress.Update(fraction, std::to_string(records.size()) + " scans, " +
                                    std::to_string(slam.stats().updates) + " updates");
  }
  reader_thread.join();
  progress.Finish();
  if (reader_error) std::rethrow_exception(reader_error);
  if (records.empty()) throw mapper::InputError(input + ": no laser scans in the input");
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double filter_rss = apps::PeakRssMb();
  const double cpu = apps::CpuSeconds();  // before the exports below allocate their own

  // Trajectory: processed scans take the best particle's pose; the others chain the raw
  // odometry increment onto the last processed pose (REFERENCE.md scoring protocol).
  // Keep only what the outputs need (best map and path, figures) and free the other particles
  // before the exports allocate, so peak memory is the larger of the two, not their sum.
  const mapper::FilterStats st = slam.stats();
  const std::size_t distinct_tiles = slam.DistinctTiles();
  const mapper::Particle best = slam.best();
  // The drift model's error tree, for the relation NEES (small: one node per update).
  const mapper::DriftModel drift =
      relations_path.empty() ? mapper::DriftModel(options.drift) : slam.drift();
  slam_ptr.reset();
  const mapper::ConsistencyTrack consistency =
      truth_path.empty() ? mapper::ConsistencyTrack{}
                         : ScoreAgainstTruth(estimates, truth, truth_path, input);
  // Hand the particles' freed tiles back to the system: they were allocated by every filter
  // thread, so the arenas of the other threads would keep them while the exports below, on this
  // thread, allocate anew (Intel seeds 1-3: the run's peak is the filter's, 31-37 MB, instead
  // of 47-51 MB).
  malloc_trim(0);
  const auto path = mapper::PathTo(best.node.get());
  std::vector<Pose2> by_step(path.size());
  const bool mean = options.trajectory_estimate == mapper::TrajectoryEstimate::kMean;
  for (const auto* n : path)
    by_step[static_cast<size_t>(n->step())] = mean ? n->estimate() : n->pose();
  std::ostringstream traj;
  traj << "# timestamp x y theta (best particle; unprocessed scans: last processed pose + "
          "odometry)\n";
  Pose2 anchor_pose, anchor_odom;
  std::size_t anchor_step = 0;
  std::vector<mapper::TimedPose> timed;  // for --relations: the trajectory, and each scan's update
  std::vector<std::size_t> update_of;
  std::vector<Pose2> per_scan;  // what map.png draws: one pose per scan, as trajectory.txt
  per_scan.reserve(records.size());
  char line[160];
  for (const ScanRecord& r : records) {
    Pose2 p;
    if (r.step >= 0) {
      p = by_step[static_cast<size_t>(r.step)];
      anchor_pose = p;
      anchor_odom = r.odom;
      anchor_step = static_cast<std::size_t>(r.step);
    } else {
      p = anchor_pose * mapper::Between(anchor_odom, r.odom);
    }
    per_scan.push_back(p);
    if (!relations.empty()) {
      timed.push_back({r.timestamp_s, p});
      update_of.push_back(anchor_step);
    }
    std::snprintf(line, sizeof line, " %.6f %.6f %.6f\n", p.x, p.y, p.theta);
    traj << r.timestamp << line;
  }
  mapper::WriteFileAtomic(out + "/trajectory.txt", traj.str());

  const mapper::GridImage image = mapper::RasterizeTrinary(best.map);
  mapper::WriteMapServer(image, out, "map");
  mapper::WriteMapPng(image, per_scan, out + "/map.png");
  mapper::WriteOctomap(best.map, options.octomap_height_m, out + "/map.bt");

  const double rss = apps::PeakRssMb();
  mapper::Json js;
  js["scans_read"] = reader.scans_read();
  js["scans_processed"] = st.updates;
  js["scans_skipped_malformed"] = reader.malformed();
  js["first_malformed"] = reader.first_malformed();
  js["particles"] = options.particles;
  js["threads"] = options.threads > 0 ? options.threads : 0;
  js["seed"] = options.seed;
  js["resamples"] = st.resamples;
  js["proposals"] = st.proposals;
  js["proposal_fallbacks"] = st.fallbacks;
  js["heading_drift_rad_per_m"] = st.heading_drift_rad_per_m;
  js["odometry_scale_error"] = st.odometry_scale_error;
  js["distinct_tiles"] = distinct_tiles;
  js["peak_live_tiles"] = st.peak_live_tiles;
  js["tile_bytes"] = mapper::kBlockBytes;
  js["wall_s"] = wall;
  js["cpu_s"] = cpu;
  js["realtime_factor"] = (t_max - t_min) / std::max(wall, 1e-9);
  js["peak_rss_mb_filter"] = filter_rss;
  js["peak_rss_mb"] = rss;
  std::string nees_note;
  if (!relations.empty()) {
    const mapper::RelationReport rr = mapper::EvaluateRelations(relations, timed);
    if (rr.used == 0)
      throw mapper::InputError(relations_path + ": none of its " + std::to_string(rr.relations) +
                               " relations has both timestamps in " + input);
    js["relations_used"] = rr.used;
    js["relation_translation_m"] = rr.translation_m.mean;
    js["relation_rotation_deg"] = rr.rotation_deg.mean;
    char text[320];
    std::snprintf(text, sizeof text,
                  "relations %zu of %zu: translational error %.4f m, rotational %.3f deg\n",
                  rr.used, rr.relations, rr.translation_m.mean, rr.rotation_deg.mean);
    nees_note += text;
    if (options.drift.enabled) {
      const mapper::RelationConsistency rc =
          mapper::ScoreRelations(relations, timed, update_of, drift);
      mapper::AddRelationConsistencyKeys(rc, &js);
      std::snprintf(
          text, sizeof text,
          "relation NEES (3 DOF, consistent: 3; drift covariance of the relative pose) "
          "median %.3g, mean %.3g, p95 %.3g; inside the 95 %% region %.1f %% of %zu (x-y: "
          "median %.3g, %.1f %%)\n",
          rc.figures.nees_median, rc.figures.nees_mean, rc.figures.nees_p95,
          100.0 * rc.figures.truth_in_95, rc.figures.updates, rc.figures.nees_xy_median,
          100.0 * rc.figures.truth_in_95_xy);
      nees_note += text;
    }
  }
  if (!truth_path.empty()) {
    const mapper::ConsistencyReport c = consistency.Report();
    js["nees_updates"] = c.updates;
    mapper::AddConsistencyKeys(c, &js);
    mapper::WriteFileAtomic(out + "/consistency.csv", consistency.Csv());
    const std::string why = mapper::PlotNees(out + "/consistency.csv", out + "/nees.png",
                                             "rbpf-slam " + input + ": pose error against truth");
    nees_note += mapper::ConsistencyLine(c) + (why.empty() ? "" : "; no nees.png: " + why) + "\n";
  }
  mapper::WriteFileAtomic(out + "/stats.json", mapper::WriteJson(js, {/*indent=*/2}) + "\n");
  out_dir.Commit();

  std::printf("scans read %zu, processed %zu, malformed %zu%s%s\n", reader.scans_read(), st.updates,
              reader.malformed(), reader.malformed() ? " (first: " : "",
              reader.malformed() ? (reader.first_malformed() + ")").c_str() : "");
  std::printf("particles %d, resamples %zu, proposal fallbacks %zu of %zu\n", options.particles,
              st.resamples, st.fallbacks, st.proposals);
  std::printf("cpu %.2f s, ", cpu);
  std::printf("wall %.2f s, realtime factor %.1f, peak RSS %.1f MB (%.1f MB before writing maps)\n",
              wall, (t_max - t_min) / std::max(wall, 1e-9), rss, filter_rss);
  std::fputs(nees_note.c_str(), stdout);
  std::printf("wrote %s/{map.pgm,map.yaml,map.png,map.bt,trajectory.txt,stats.json,%s%s}\n",
              out_dir.dir().c_str(), truth_path.empty() ? "" : "consistency.csv,nees.png,",
              mapper::kManifestName);
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return rbpf::apps::RunMain("rbpf-slam", Run, argc, argv); }
