// rbpf-eval: scores a trajectory against reference relations (Kümmerle et al. 2009).
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "cli.h"
#include "mapper/error.h"
#include "mapper/json.h"
#include "mapper/relations.h"
#include "sim/metrics.h"

namespace {

// The figures with 6 decimals, as the text output's precision allows comparing them.
constexpr rbpf::mapper::JsonFormat kFigures{/*indent=*/-1, /*digits=*/6, /*fixed=*/true};

int Agreement(const std::vector<std::string>& files, bool json) {
  if (files.size() < 2)
    throw rbpf::mapper::InputError("usage: --agreement needs two or more trajectories");
  std::vector<std::vector<rbpf::mapper::TimedPose>> runs;
  for (const std::string& f : files) runs.push_back(rbpf::mapper::ReadTrajectory(f));
  const rbpf::sim::Agreement a = rbpf::sim::SeedAgreement(runs);
  if (a.poses == 0)
    throw rbpf::mapper::InputError(files[0] + ": no timestamp is in every one of the " +
                                   std::to_string(files.size()) + " trajectories");
  if (json) {
    rbpf::mapper::Json j;
    j["poses"] = a.poses;
    j["rmse_m"] = a.rmse_m;
    j["worst_rmse_m"] = a.worst_rmse_m;
    j["worst"] = files[a.worst];
    std::printf("%s\n", rbpf::mapper::WriteJson(j, kFigures).c_str());
    return 0;
  }
  std::printf("poses %zu at the timestamps of all %zu trajectories\n", a.poses, files.size());
  for (size_t k = 0; k < files.size(); ++k)
    std::printf("%s: RMSE %.4f m against the consensus\n", files[k].c_str(), a.rmse_m[k]);
  std::printf("worst %.4f m (%s)\n", a.worst_rmse_m, files[a.worst].c_str());
  return 0;
}

int Run(int argc, char** argv) {
  const auto app = rbpf::apps::NewApp(
      "rbpf-eval",
      "Scores a trajectory: with --relations, the relation metric of Kuemmerle et al. 2009; with "
      "--truth, ATE (after the least-squares rigid alignment, and after aligning the first pose) "
      "and RPE per metre against a ground-truth trajectory (rbpf-sim's truth.txt), poses paired "
      "by timestamp. With --agreement, how far several runs of one log (other seeds) are from "
      "their consensus, for logs without ground truth. All files hold 'timestamp x y theta' "
      "lines.",
      "Exit codes: 0 done, 2 bad input (also when no relation or pose pairs up).");
  std::string trajectory, relations, truth;
  std::vector<std::string> runs;
  bool json = false;
  CLI::Option* traj_opt = app->add_option("--trajectory", trajectory, "the trajectory to score");
  app->add_option("--agreement", runs,
                  "two or more trajectories of one log (e.g. rbpf-slam's with other seeds): each "
                  "one's RMSE against their consensus, the per-timestamp median after rigid "
                  "alignment, and the worst")
      ->expected(2, 1000)
      ->excludes(traj_opt);
  app->add_option("--relations", relations, "relations file (Kuemmerle et al. 2009)");
  app->add_option("--truth", truth, "ground-truth trajectory");
  app->add_flag("--json", json, "print the figures as one JSON object");
  if (!rbpf::apps::ParseCommandLine(*app, argc, argv)) return 0;
  if (!runs.empty()) {
    if (!relations.empty() || !truth.empty())
      throw rbpf::mapper::InputError("usage: --agreement takes no --relations or --truth");
    return Agreement(runs, json);
  }
  if (trajectory.empty())
    throw rbpf::mapper::InputError("usage: --trajectory or --agreement is required (see --help)");
  if (relations.empty() && truth.empty())
    throw rbpf::mapper::InputError("usage: --relations or --truth is required (see --help)");
  if (!truth.empty()) {
    const auto true_poses = rbpf::mapper::ReadTrajectory(truth);
    const auto est = rbpf::mapper::ReadTrajectory(trajectory);
    std::vector<rbpf::mapper::Pose2> a, b;
    const size_t missing = rbpf::sim::PairByTime(true_poses, est, &a, &b);
    if (a.empty())
      throw rbpf::mapper::InputError(trajectory + ": no pose has a timestamp of the truth file " +
                                     truth);
    const auto e = rbpf::sim::EvaluateTrajectory(a, b);
    if (json) {
      rbpf::mapper::Json j;
      j["poses"] = e.poses;
      j["missing"] = missing;
      j["ate_rmse_m"] = e.ate_rmse_m;
      j["ate_first_pose_rmse_m"] = e.ate_first_pose_rmse_m;
      j["ate_max_m"] = e.ate_max_m;
      j["rpe_trans_per_m"] = e.rpe_trans_per_m;
      j["rpe_rot_deg_per_m"] = e.rpe_rot_deg_per_m;
      std::printf("%s\n", rbpf::mapper::WriteJson(j, kFigures).c_str());
    } else {
      std::printf("poses %zu paired, %zu without a truth timestamp\n", e.poses, missing);
      std::printf(
          "ATE %.4f m RMSE (max %.4f) after rigid alignment; %.4f m aligned by the first pose\n",
          e.ate_rmse_m, e.ate_max_m, e.ate_first_pose_rmse_m);
      std::printf("RPE %.3f %% of distance, %.3f deg per m (1 m segments)\n",
                  100.0 * e.rpe_trans_per_m, e.rpe_rot_deg_per_m);
    }
    if (relations.empty()) return 0;
  }
  const auto rel = rbpf::mapper::ReadRelations(relations);
  const auto traj = rbpf::mapper::ReadTrajectory(trajectory);
  const auto r = rbpf::mapper::EvaluateRelations(rel, traj);
  if (r.used == 0)
    throw rbpf::mapper::InputError(trajectory + ": none of the " + std::to_string(r.relations) +
                                   " relations of " + relations +
                                   " has both timestamps in the trajectory");
  if (json) {
    const auto spread = [](const auto& e) {
      return rbpf::mapper::Json{{"mean", e.mean}, {"std", e.stddev}, {"max", e.max}};
    };
    rbpf::mapper::Json j;
    j["relations"] = r.relations;
    j["used"] = r.used;
    j["missing"] = r.missing;
    j["translation_m"] = spread(r.translation_m);
    j["rotation_deg"] = spread(r.rotation_deg);
    std::printf("%s\n", rbpf::mapper::WriteJson(j, kFigures).c_str());
  } else {
    std::printf("relations %zu, used %zu, missing %zu (timestamps not in the trajectory)\n",
                r.relations, r.used, r.missing);
    std::printf("translational error %.4f +- %.4f m (max %.4f)\n", r.translation_m.mean,
                r.translation_m.stddev, r.translation_m.max);
    std::printf("rotational error    %.3f +- %.3f deg (max %.3f)\n", r.rotation_deg.mean,
                r.rotation_deg.stddev, r.rotation_deg.max);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return rbpf::apps::RunMain("rbpf-eval", Run, argc, argv); }
