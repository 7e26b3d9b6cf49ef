// "Where next?" for a robot that feeds its raw sensing: laser scans with their odometry poses go
// into this project's filter (the RBPF grid SLAM of mapper/), and each question is answered on
// the filter's maps, so the information-gain strategies (`ig`, `ig-map`) work too. The goals
// are in the filter's map frame (the odometry frame of the first scan).
//
//   rbpf::exploration::StreamingExplorer explorer(mapper_options, explorer_options);
//   for each scan: explorer.AddScan(scan);   // scan.odom: the robot's odometry pose then
//   const rbpf::exploration::Suggestion s = explorer.WhereNext();
#pragma once

#include <memory>

#include "exploration/options.h"
#include "exploration/suggest.h"
#include "mapper/laser_scan.h"
#include "mapper/options.h"
#include "mapper/rbpf.h"

namespace rbpf::exploration {

class StreamingExplorer {
 public:
  // `explorer.strategy` names the strategy (InputError for an unknown one); `mapper` are the
  // filter's options (LoadExplorationMapperOptions gives the ones the loop uses).
  StreamingExplorer(const mapper::MapperOptions& mapper, const ExplorerOptions& explorer);
  ~StreamingExplorer();

  // Feeds one scan; true when the filter updated on it (it does once the robot moved far enough).
  bool AddScan(const mapper::LaserScan& scan);
  // The ranked goals on the best particle's map from its pose, at most `max_goals`. Before the
  // first update there is no map: status "no-map" and a reason.
  Suggestion WhereNext(size_t max_goals = 10);

  const mapper::RbpfSlam& filter() const { return *slam_; }

 private:
  ExplorerOptions options_;
  std::unique_ptr<mapper::RbpfSlam> slam_;
  std::unique_ptr<ExplorationPlanner> planner_;
  SensorModel sensor_;
  bool updated_ = false;
};

}  // namespace rbpf::exploration
