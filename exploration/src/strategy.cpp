#include "exploration/strategy.h"

#include <algorithm>
#include <cmath>

namespace rbpf::exploration {

SensorModel SensorOf(const mapper::LaserScan& scan, double max_usable_range_m) {
  SensorModel sensor;
  for (float a : scan.angles_rad) sensor.angles_rad.push_back(a);
  sensor.max_range_m =
      scan.max_range_m > 0.0 ? std::min(scan.max_range_m, max_usable_range_m) : max_usable_range_m;
  return sensor;
}

const char* ToString(CandidateType t) {
  static constexpr const char* kNames[] = {"frontier", "loop-closing", "revisit"};
  return kNames[static_cast<int>(t)];
}

Candidate CandidateAt(const MapSnapshot& map, CandidateType type, int frontier,
                      const Eigen::Vector2i& cell, double heading, double cost) {
  Candidate c;
  c.type = type;
  c.frontier = frontier;
  c.goal_cell = cell;
  const Eigen::Vector2d p = map.Center(cell.x(), cell.y());
  c.goal = {p.x(), p.y(), heading};
  c.path_m = cost;
  return c;
}

namespace {

Candidate FromFrontier(const DecisionInput& in, int index, const Eigen::Vector2i& cell,
                       double cost) {
  const Frontier& f = (*in.frontiers)[static_cast<size_t>(index)];
  return CandidateAt(*in.map, CandidateType::kFrontier, index, cell, f.heading, cost);
}

class FrontierStrategy : public Strategy {
 public:
  explicit FrontierStrategy(double timeout) : timeout_(timeout) {}
  std::string name() const override { return "frontier"; }
  double progress_timeout_s() const override { return timeout_; }
  std::vector<Candidate> Candidates(const DecisionInput& in) const override {
    std::vector<Candidate> out;
    for (size_t i = 0; i < in.frontiers->size(); ++i) {
      const Frontier& f = (*in.frontiers)[i];
      if (!f.reachable()) continue;
      Candidate c = FromFrontier(in, static_cast<int>(i), f.nearest_goal, f.nearest_cost_m);
      c.score = -f.nearest_cost_m;
      c.terms = {{"path_m", f.nearest_cost_m}, {"size_m", f.size_m}};
      out.push_back(std::move(c));
    }
    return out;
  }

 private:
  double timeout_;
};

class ExploreLiteStrategy : public Strategy {
 public:
  explicit ExploreLiteStrategy(const ExploreLiteParams& p) : p_(p) {}
  std::string name() const override { return "explore-lite"; }
  double progress_timeout_s() const override { return p_.progress_timeout_s; }
  std::vector<Candidate> Candidates(const DecisionInput& in) const override {
    std::vector<Candidate> out;
    const double res = in.map->resolution;
    for (size_t i = 0; i < in.frontiers->size(); ++i) {
      const Frontier& f = (*in.frontiers)[i];
      if (!f.reachable()) continue;
      const double size_cells = static_cast<double>(f.cells.size());
      const double cost =
          p_.potential_scale * f.min_distance_m * res - p_.gain_scale * size_cells * res;
      Candidate c = FromFrontier(in, static_cast<int>(i), f.centroid_goal, f.centroid_cost_m);
      c.score = -cost;
      c.terms = {{"cost", cost},
                 {"min_distance_m", f.min_distance_m},
                 {"size_cells", size_cells},
                 {"path_m", f.centroid_cost_m}};
      out.push_back(std::move(c));
    }
    return out;
  }

 private:
  ExploreLiteParams p_;
};

}  // namespace

std::unique_ptr<Strategy> MakeFrontierStrategy(double progress_timeout_s) {
  return std::make_unique<FrontierStrategy>(progress_timeout_s);
}

std::unique_ptr<Strategy> MakeExploreLiteStrategy(const ExploreLiteParams& params) {
  return std::make_unique<ExploreLiteStrategy>(params);
}

}  // namespace rbpf::exploration
