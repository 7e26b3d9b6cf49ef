// The streaming call: scans into the RBPF, decisions on its particles (the loop's way of asking,
// without its simulator and navigation).
#include "exploration/streaming.h"

#include "exploration/entropy.h"

namespace rbpf::exploration {

StreamingExplorer::StreamingExplorer(const mapper::MapperOptions& mapper,
                                     const ExplorerOptions& explorer)
    : options_(explorer),
      slam_(std::make_unique<mapper::RbpfSlam>(mapper)),
      planner_(std::make_unique<ExplorationPlanner>(explorer.planner, MakeStrategy(explorer))) {}

StreamingExplorer::~StreamingExplorer() = default;

bool StreamingExplorer::AddScan(const mapper::LaserScan& scan) {
  // The laser as the information-gain strategies simulate it, from its first scan (as the loop
  // does).
  if (sensor_.angles_rad.empty()) sensor_ = SensorOf(scan, slam_->options().max_usable_range_m);
  const bool updated = slam_->AddScan(scan);
  updated_ = updated_ || updated;
  return updated;
}

Suggestion StreamingExplorer::WhereNext(size_t max_goals) {
  if (!updated_) {
    Suggestion s;
    s.status = "no-map";
    s.reason = "the filter has not integrated a scan yet";
    return s;
  }
  const FilterState filter{ViewOf(*slam_), sensor_, &slam_->options()};
  // With the path planned, as the loop decides: without it the planner only ranks (the loop's
  // check between decisions), and the information-gain strategies skip their gains.
  const Decision d =
      planner_->Decide(slam_->best().map, slam_->best().pose, /*plan_path=*/true, &filter);
  return SuggestionOf(d, mapper::Pose2{}, max_goals);
}

}  // namespace rbpf::exploration
