// rbpf-eval: scores a trajectory against reference relations (Kümmerle et al. 2009).
#include <cstdio>
#include <iostream>

#include "cli.h"
#include "mapper/error.h"
#include "mapper/relations.h"

namespace {

constexpr const char* kUsage =
    "usage: rbpf-eval --relations FILE --trajectory FILE [--json]\n"
    "Relation metric of Kuemmerle et al. 2009 over a trajectory of 'timestamp x y theta' lines.\n";

int Run(int argc, char** argv) {
  const rbpf::apps::Args args(argc, argv, {"--relations", "--trajectory"},
                              {"--json", "--help", "-h"});
  if (args.Has("--help") || args.Has("-h")) {
    std::cout << kUsage;
    return 0;
  }
  if (!args.Has("--relations") || !args.Has("--trajectory"))
    throw rbpf::mapper::InputError(
        std::string("usage: --relations and --trajectory are required\n") + kUsage);
  const auto rel = rbpf::mapper::ReadRelations(args.Get("--relations"));
  const auto traj = rbpf::mapper::ReadTrajectory(args.Get("--trajectory"));
  const auto r = rbpf::mapper::EvaluateRelations(rel, traj);
  if (args.Has("--json")) {
    std::printf(
        "{\"relations\": %zu, \"used\": %zu, \"missing\": %zu,\n"
        " \"translation_m\": {\"mean\": %.6f, \"std\": %.6f, \"max\": %.6f},\n"
        " \"rotation_deg\": {\"mean\": %.6f, \"std\": %.6f, \"max\": %.6f}}\n",
        r.relations, r.used, r.missing, r.translation_m.mean, r.translation_m.stddev,
        r.translation_m.max, r.rotation_deg.mean, r.rotation_deg.stddev, r.rotation_deg.max);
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

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const rbpf::mapper::InputError& e) {
    std::fprintf(stderr, "rbpf-eval: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rbpf-eval: internal error: %s\n", e.what());
    return 1;
  }
}
