// Fuzz target: the relation and trajectory (truth) readers, and the metric over what they read.
// The input is a relations file, a line "--trajectory--", then a trajectory file.
#include "fuzz_util.h"
#include "mapper/error.h"
#include "mapper/relations.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto [rel, traj] = rbpf::fuzz::Split(rbpf::fuzz::Text(data, size), "\n--trajectory--\n");
  const std::string rel_path = rbpf::fuzz::WriteInput("r.relations", rel);
  const std::string traj_path = rbpf::fuzz::WriteInput("trajectory.txt", traj);
  std::vector<rbpf::mapper::Relation> relations;
  std::vector<rbpf::mapper::TimedPose> trajectory;
  try {
    relations = rbpf::mapper::ReadRelations(rel_path);
  } catch (const rbpf::mapper::InputError&) {
  }
  try {
    trajectory = rbpf::mapper::ReadTrajectory(traj_path);
  } catch (const rbpf::mapper::InputError&) {
  }
  const auto report = rbpf::mapper::EvaluateRelations(relations, trajectory);
  if (report.used + report.missing != report.relations) __builtin_trap();
  return 0;
}
