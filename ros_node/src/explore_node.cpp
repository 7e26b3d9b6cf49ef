// rbpf_explore_node: the explorer as a ROS 1 node, driving a navigation stack through move_base's
// action as explore_lite does.
//   mode slam (default): this project's RBPF on ~scan_topic and the odometry (tf odom_frame ->
//     robot_base_frame); publishes /map (the best particle's), the map_frame -> odom_frame
//     transform, /particlecloud and ~entropy (map, trajectory and joint entropy in bits).
//   mode map: explores someone else's map (costmap_topic, nav_msgs/OccupancyGrid), the robot's
//     pose from tf map_frame -> robot_base_frame.
// Both decide with the goal supervisor (exploration/goal_supervisor.h), send goals to move_base
// with the planner's path on ~plan, publish ~markers (frontiers, goal) when visualize is set, and
// shut down when exploration ends, writing ~summary (JSON) if given. Parameters: explore_lite's
// where they apply (planner_frequency, progress_timeout, potential_scale, gain_scale,
// min_frontier_size, robot_base_frame, costmap_topic, visualize), plus strategy, alpha, mode,
// particles, seed, odom_frame, map_frame, scan_topic, robot_radius, summary, and explore (false
// with mode slam: the SLAM alone, for another explorer or for mode map).
#include <geometry_msgs/PoseArray.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/Float64MultiArray.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <optional>
#include <string>

#include "exploration/entropy.h"
#include "exploration/goal_supervisor.h"
#include "exploration/options.h"
#include "exploration/planner.h"
#include "exploration/strategy.h"
#include "exploration/suggest.h"
#include "mapper/error.h"
#include "mapper/json.h"
#include "mapper/rbpf.h"
#include "move_base_navigation.h"
#include "ros_types.h"
#include "stats/statistics.h"

namespace rbpf::ros_node {
namespace {

using exploration::Termination;
using mapper::InputError;

struct Params {
  std::string mode = "slam", strategy = "frontier";
  double alpha = 300.0, planner_frequency = 1.0, progress_timeout = 30.0;
  double potential_scale = 1e-3, gain_scale = 1.0, min_frontier_size = 0.5;
  double robot_radius = 0.18;
  std::string robot_base_frame = "base_link", odom_frame = "odom", map_frame = "map";
  std::string costmap_topic = "map", scan_topic = "scan", move_base = "move_base", summary;
  bool visualize = false;
  bool explore = true;  // false (mode slam): map only, as a SLAM node for another explorer
  int particles = 30, seed = 1;
};

Params ReadParams(ros::NodeHandle& p) {
  Params o;
  p.param("mode", o.mode, o.mode);
  p.param("strategy", o.strategy, o.strategy);
  p.param("alpha", o.alpha, o.alpha);
  p.param("planner_frequency", o.planner_frequency, o.planner_frequency);
  p.param("progress_timeout", o.progress_timeout, o.progress_timeout);
  p.param("potential_scale", o.potential_scale, o.potential_scale);
  p.param("gain_scale", o.gain_scale, o.gain_scale);
  p.param("min_frontier_size", o.min_frontier_size, o.min_frontier_size);
  p.param("robot_radius", o.robot_radius, o.robot_radius);
  p.param("robot_base_frame", o.robot_base_frame, o.robot_base_frame);
  p.param("odom_frame", o.odom_frame, o.odom_frame);
  p.param("map_frame", o.map_frame, o.map_frame);
  p.param("costmap_topic", o.costmap_topic, o.costmap_topic);
  p.param("scan_topic", o.scan_topic, o.scan_topic);
  p.param("move_base", o.move_base, o.move_base);
  p.param("summary", o.summary, o.summary);
  p.param("visualize", o.visualize, o.visualize);
  p.param("explore", o.explore, o.explore);
  p.param("particles", o.particles, o.particles);
  p.param("seed", o.seed, o.seed);
  if (o.mode != "slam" && o.mode != "map")
    throw InputError("~mode: must be slam or map, got '" + o.mode + "'");
  if (!(o.planner_frequency > 0.0)) throw InputError("~planner_frequency: must be > 0");
  if (!o.explore && o.mode != "slam") throw InputError("~explore false needs ~mode slam");
  return o;
}

exploration::ExplorerOptions ExplorerOptionsOf(const Params& p) {
  exploration::ExplorerOptions e = exploration::LoadExplorerOptions("", {});
  e.strategy = p.strategy;
  e.ig.alpha = p.alpha;
  e.explore_lite.potential_scale = p.potential_scale;
  e.explore_lite.gain_scale = p.gain_scale;
  e.explore_lite.progress_timeout_s = p.progress_timeout;
  e.progress_timeout_s = p.progress_timeout;
  e.planner.frontier.min_size_m = p.min_frontier_size;
  e.planner.robot_radius_m = p.robot_radius;
  const std::string why = exploration::ExplorerSettings().Check(e);
  if (!why.empty()) throw InputError("parameters: " + why);
  return e;
}

class ExploreNode {
 public:
  ExploreNode(ros::NodeHandle& nh, ros::NodeHandle& pnh, const Params& p)
      : p_(p),
        options_(ExplorerOptionsOf(p)),
        planner_(options_.planner, exploration::MakeStrategy(options_)),
        nav_(pnh, p.move_base, p.map_frame, p.progress_timeout),
        listener_(tf_),
        supervisor_(planner_, nav_, Supervisor(options_), Events()) {
    markers_ = pnh.advertise<visualization_msgs::MarkerArray>("markers", 1);
    if (p.mode == "slam") {
      mapper::MapperOptions m = exploration::LoadExplorationMapperOptions(
          "", {"particles=" + std::to_string(p.particles), "seed=" + std::to_string(p.seed)});
      slam_.emplace(m);
      map_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("map", 1, /*latch=*/true);
      cloud_pub_ = nh.advertise<geometry_msgs::PoseArray>("particlecloud", 1);
      entropy_pub_ = pnh.advertise<std_msgs::Float64MultiArray>("entropy", 10);
      scan_sub_ = nh.subscribe(p.scan_topic, 20, &ExploreNode::OnScan, this);
    } else {
      map_sub_ = nh.subscribe(p.costmap_topic, 1, &ExploreNode::OnMap, this);
    }
  }

  // Runs until exploration ends or ROS shuts down; returns how it ended.
  std::optional<Termination> Run() {
    if (!p_.explore) {  // the SLAM alone: the scans in the callbacks, map -> odom here
      ROS_INFO("rbpf_explore: mapping only");
      ros::Rate rate(20.0);
      while (ros::ok()) {
        ros::spinOnce();
        PublishMapToOdom(ros::Time::now());
        rate.sleep();
      }
      return std::nullopt;
    }
    ROS_INFO("rbpf_explore: waiting for %s", p_.move_base.c_str());
    while (ros::ok() && !nav_.WaitForServer(1.0)) ros::spinOnce();
    ROS_INFO("rbpf_explore: %s mode, strategy %s", p_.mode.c_str(), p_.strategy.c_str());
    ros::Rate rate(20.0);
    ros::Time last_check(0);
    while (ros::ok()) {
      ros::spinOnce();
      const ros::Time now = ros::Time::now();
      PublishMapToOdom(now);
      std::optional<exploration::RobotState> robot = RobotNow(now);
      if (robot) {
        nav_.Tick(map_T_grid_ * robot->estimate, now);
        if (const auto end = supervisor_.Update(*robot)) return end;
        const bool check_due =
            (now - last_check).toSec() >= 1.0 / p_.planner_frequency || !supervisor_.has_goal();
        if (HaveMap() && supervisor_.Due() && check_due) {
          last_check = now;
          if (const auto end = Decide(*robot)) return end;
        }
      }
      rate.sleep();
    }
    return std::nullopt;
  }

  void WriteSummary(const std::optional<Termination>& end) const {
    if (p_.summary.empty()) return;
    mapper::Json j;
    j["termination"] = end ? exploration::ToString(*end) : "interrupted";
    j["decisions"] = supervisor_.decisions();
    const auto& s = supervisor_.decision_seconds();
    j["decision_time_p50_s"] = s.empty() ? 0.0 : stats::Quantile(s, 0.5);
    j["decision_time_p95_s"] = s.empty() ? 0.0 : stats::Quantile(s, 0.95);
    j["sim_time_s"] = ros::Time::now().toSec();
    std::ofstream(p_.summary) << mapper::WriteJson(j) << "\n";
  }

 private:
  static exploration::SupervisorOptions Supervisor(const exploration::ExplorerOptions& e) {
    exploration::SupervisorOptions so;
    so.hysteresis = e.hysteresis;
    so.ratio = e.ratio;
    so.retry_rounds = e.retry_rounds;
    return so;
  }
  exploration::GoalSupervisor::Events Events() {
    exploration::GoalSupervisor::Events ev;
    ev.decision = [this](const exploration::Decision& d, const std::string& why,
                         const mapper::Pose2&, long number) {
      ROS_INFO("rbpf_explore: decision %ld (%s after %s), %zu frontiers", number,
               exploration::ToString(d.status), why.c_str(), d.frontiers);
      if (p_.visualize) PublishMarkers(d);
    };
    return ev;
  }

  bool HaveMap() const { return slam_ ? have_update_ : grid_.has_value(); }

  // The odometry pose (tf odom -> base, latest) and the estimate in the planner's grid frame.
  std::optional<exploration::RobotState> RobotNow(const ros::Time& now) {
    geometry_msgs::TransformStamped odom;
    try {
      odom = tf_.lookupTransform(p_.odom_frame, p_.robot_base_frame, ros::Time(0));
    } catch (const tf2::TransformException& e) {
      ROS_WARN_THROTTLE(5.0, "rbpf_explore: no odometry yet (%s)", e.what());
      return std::nullopt;
    }
    exploration::RobotState r;
    r.now_s = now.toSec();
    r.odom = PoseOf(odom.transform);
    if (slam_) {
      if (!have_update_) return std::nullopt;
      r.estimate = est_at_update_ * mapper::Between(odom_at_update_, r.odom);
      return r;
    }
    try {
      const auto t = tf_.lookupTransform(p_.map_frame, p_.robot_base_frame, ros::Time(0));
      r.estimate = map_T_grid_.inverse() * PoseOf(t.transform);
    } catch (const tf2::TransformException& e) {
      ROS_WARN_THROTTLE(5.0, "rbpf_explore: no %s -> %s yet (%s)", p_.map_frame.c_str(),
                        p_.robot_base_frame.c_str(), e.what());
      return std::nullopt;
    }
    return r;
  }

  std::optional<Termination> Decide(const exploration::RobotState& robot) {
    if (slam_) {
      const exploration::FilterState filter{exploration::ViewOf(*slam_), sensor_,
                                            &slam_->options()};
      return supervisor_.Decide(slam_->best().map, robot, &filter);
    }
    return supervisor_.Decide(*grid_, robot, nullptr);
  }

  void OnScan(const sensor_msgs::LaserScan::ConstPtr& msg) {
    geometry_msgs::TransformStamped odom, mount;
    try {
      odom = tf_.lookupTransform(p_.odom_frame, p_.robot_base_frame, msg->header.stamp,
                                 ros::Duration(0.5));
      mount = tf_.lookupTransform(p_.robot_base_frame, msg->header.frame_id, ros::Time(0),
                                  ros::Duration(0.5));
    } catch (const tf2::TransformException& e) {
      ROS_WARN_THROTTLE(5.0, "rbpf_explore: scan skipped (%s)", e.what());
      return;
    }
    const mapper::LaserScan scan = ScanOf(*msg, PoseOf(odom.transform), PoseOf(mount.transform));
    supervisor_.Sensed(scan.odom, &scan);
    if (sensor_.angles_rad.empty())
      sensor_ = exploration::SensorOf(scan, slam_->options().max_usable_range_m);
    if (!slam_->AddScan(scan)) return;
    est_at_update_ = slam_->best().pose;
    odom_at_update_ = scan.odom;
    have_update_ = true;
    supervisor_.MapUpdated();
    nav_msgs::OccupancyGrid map = OccupancyGridOf(slam_->best().map);
    map.header.stamp = msg->header.stamp;
    map.header.frame_id = p_.map_frame;
    map_pub_.publish(map);
    geometry_msgs::PoseArray cloud;
    cloud.header = map.header;
    for (const auto& particle : slam_->particles()) cloud.poses.push_back(PoseMsg(particle.pose));
    cloud_pub_.publish(cloud);
    const exploration::FilterUncertainty u =
        exploration::UncertaintyOf(exploration::ViewOf(*slam_), slam_->best().map.KnownBounds(),
                                   exploration::PoseEntropyFloor{});
    std_msgs::Float64MultiArray e;
    e.data = {u.map_bits, u.trajectory_bits, u.joint_bits};
    entropy_pub_.publish(e);
  }

  void OnMap(const nav_msgs::OccupancyGrid::ConstPtr& msg) {
    const exploration::MapMessage m = MapMessageOf(*msg);
    // The planner keeps one grid frame (the first map's origin), so that the goals it set aside
    // stay where they were when the map grows: a map whose origin moved by whole cells goes in
    // at that offset; any other change starts a new frame.
    const double res = m.resolution;
    Eigen::Vector2i offset(0, 0);
    bool same = grid_ && std::abs(res - map_res_) < 1e-9 &&
                std::abs(mapper::NormalizeAngle(m.origin.theta - map_T_grid_.theta)) < 1e-9;
    if (same) {
      const Eigen::Vector2d d = (map_T_grid_.inverse() * m.origin).translation() / res;
      offset = {static_cast<int>(std::lround(d.x())), static_cast<int>(std::lround(d.y()))};
      same = (d - offset.cast<double>()).norm() < 1e-3;
    }
    if (!same) {
      if (grid_) ROS_WARN("rbpf_explore: the map's frame changed; goals set aside are reset");
      map_T_grid_ = m.origin;
      map_res_ = res;
      offset = {0, 0};
      nav_.SetGridFrame(map_T_grid_);
    }
    try {
      grid_.emplace(exploration::GridOf(m, offset));
    } catch (const InputError& e) {
      ROS_ERROR_THROTTLE(5.0, "rbpf_explore: %s: %s", p_.costmap_topic.c_str(), e.what());
      return;
    }
    supervisor_.MapUpdated();
  }

  void PublishMapToOdom(const ros::Time& now) {
    if (!slam_ || !have_update_ || now == last_map_to_odom_) return;  // once per stamp
    last_map_to_odom_ = now;
    broadcaster_.sendTransform(TransformStampedOf(now, p_.map_frame, p_.odom_frame,
                                                  est_at_update_ * odom_at_update_.inverse()));
  }

  void PublishMarkers(const exploration::Decision& d) {
    visualization_msgs::MarkerArray a;
    visualization_msgs::Marker f;
    f.header.frame_id = p_.map_frame;
    f.header.stamp = ros::Time::now();
    f.ns = "frontiers";
    f.type = visualization_msgs::Marker::POINTS;
    f.scale.x = f.scale.y = 0.05;
    f.color.r = f.color.b = 0.9f;
    f.color.a = 1.0f;
    f.pose.orientation.w = 1.0;
    for (const auto& fr : planner_.frontiers())
      for (const auto& c : fr.cells) {
        const Eigen::Vector2d p = map_T_grid_ * planner_.snapshot().Center(c.x(), c.y());
        geometry_msgs::Point q;
        q.x = p.x();
        q.y = p.y();
        f.points.push_back(q);
      }
    a.markers.push_back(f);
    if (const exploration::Candidate* b = d.best()) {
      visualization_msgs::Marker g;
      g.header = f.header;
      g.ns = "goal";
      g.type = visualization_msgs::Marker::ARROW;
      g.pose = PoseMsg(map_T_grid_ * b->goal);
      g.scale.x = 0.4;
      g.scale.y = g.scale.z = 0.08;
      g.color.b = 0.9f;
      g.color.g = 0.3f;
      g.color.a = 1.0f;
      a.markers.push_back(g);
    }
    markers_.publish(a);
  }

  Params p_;
  exploration::ExplorerOptions options_;
  exploration::ExplorationPlanner planner_;
  MoveBaseNavigation nav_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener listener_;
  tf2_ros::TransformBroadcaster broadcaster_;
  exploration::GoalSupervisor supervisor_;
  ros::Publisher map_pub_, cloud_pub_, entropy_pub_, markers_;
  ros::Subscriber scan_sub_, map_sub_;
  std::optional<mapper::RbpfSlam> slam_;
  exploration::SensorModel sensor_;
  bool have_update_ = false;
  mapper::Pose2 est_at_update_, odom_at_update_;
  std::optional<mapper::OccupancyGrid> grid_;
  mapper::Pose2 map_T_grid_;
  double map_res_ = 0.0;
  ros::Time last_map_to_odom_{0, 0};
};

}  // namespace
}  // namespace rbpf::ros_node

int main(int argc, char** argv) {
  ros::init(argc, argv, "rbpf_explore");
  ros::NodeHandle nh, pnh("~");
  try {
    const rbpf::ros_node::Params p = rbpf::ros_node::ReadParams(pnh);
    ros::Time::waitForValid();
    rbpf::ros_node::ExploreNode node(nh, pnh, p);
    const auto end = node.Run();
    node.WriteSummary(end);
    ROS_INFO("rbpf_explore: exploration ended: %s",
             end ? rbpf::exploration::ToString(*end) : "interrupted");
    ros::shutdown();
    return 0;
  } catch (const rbpf::mapper::InputError& e) {
    ROS_FATAL("rbpf_explore: %s", e.what());
    return 2;
  }
}
