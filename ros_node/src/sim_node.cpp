// rbpf_sim_node: the simulator as a ROS 1 node, for closed-loop tests of rbpf_explore_node (or any
// explorer) through ROS alone. It publishes /clock (simulated time, at ~real_time_factor times
// the wall clock), /scan, /odom, tf odom -> base_link at every odometry sample and scan, and
// base_link -> laser on /tf_static. It serves a minimal move_base action: each goal is driven by
// the project's own navigation (loop/sim_navigation.h: pure pursuit on the estimated pose, map
// -> odom from tf, and the turn at the goal) along the path the explorer published on ~plan_topic
// (a real move_base plans its own; a straight line when none came with the goal). At shutdown
// it writes ~summary (JSON): the coverage of the last /map against the world, collisions,
// distance, simulated time.
#include <actionlib/server/simple_action_server.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include <chrono>
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "exploration/suggest.h"
#include "loop/sim_navigation.h"
#include "mapper/error.h"
#include "mapper/json.h"
#include "ros_types.h"
#include "sim/metrics.h"
#include "sim/simulator.h"
#include "sim/world.h"

namespace rbpf::ros_node {
namespace {

using exploration::NavStatus;
using MoveBaseServer = actionlib::SimpleActionServer<move_base_msgs::MoveBaseAction>;

class SimNode {
 public:
  SimNode(ros::NodeHandle& nh, ros::NodeHandle& pnh, const sim::World& world, std::uint64_t seed,
          double real_time_factor, const std::string& plan_topic)
      : world_(world),
        sim_(world, seed),
        rtf_(real_time_factor),
        nav_(world.options().follower, world.options().robot, 0.5 * world.resolution(), 15.0),
        listener_(tf_),
        server_(nh, "move_base", false) {
    clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("clock", 10);
    scan_pub_ = nh.advertise<sensor_msgs::LaserScan>("scan", 20);
    odom_pub_ = nh.advertise<nav_msgs::Odometry>("odom", 50);
    map_sub_ = nh.subscribe("map", 1, &SimNode::OnMap, this);
    plan_sub_ = nh.subscribe(plan_topic, 5, &SimNode::OnPlan, this);
    server_.registerGoalCallback([this] { OnGoal(); });
    server_.registerPreemptCallback([this] { OnPreempt(); });
    server_.start();
    (void)pnh;
  }

  void Run() {
    PublishClock(0.0);
    PublishMount();
    PublishOdometry(0.0, sim_.odometry(), {});
    const double step = world_.options().step_s;
    auto next = std::chrono::steady_clock::now();
    const auto period = std::chrono::duration<double>(step / rtf_);
    bool collided = false;
    while (ros::ok()) {
      ros::spinOnce();
      const double t = sim_.time();
      const mapper::Pose2 odom = sim_.odometry();
      const mapper::Pose2 estimate = MapToOdom() * odom;
      if (pending_ && (PlanFor(pending_goal_) || ++pending_steps_ > 20)) StartGoal(estimate);
      const sim::Twist cmd = nav_.Step({t, odom, estimate, sim_.robot().velocity(), collided});
      if (server_.isActive() && !pending_ && nav_.status() != NavStatus::kActive) {
        if (nav_.status() == NavStatus::kSucceeded)
          server_.setSucceeded();
        else
          server_.setAborted(move_base_msgs::MoveBaseResult(),
                             exploration::ToString(nav_.status()));
      }
      const sim::StepOutput out = sim_.Step(cmd);
      collided = out.collided;
      PublishClock(sim_.time());
      if (out.scan)  // the scan's odometry first, at its stamp, for the explorer's lookup
        PublishOdometry(out.scan->scan.timestamp_s, out.scan->scan.odom, sim_.robot().velocity());
      if (out.odometry)
        PublishOdometry(out.odometry->t, out.odometry->odom, out.odometry->velocity);
      if (out.scan) PublishScan(out.scan->scan);
      nav_.Sensed(sim_.odometry(), out.scan ? &out.scan->scan : nullptr);
      next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
      std::this_thread::sleep_until(next);
    }
  }

  void WriteSummary(const std::string& path) const {
    if (path.empty()) return;
    mapper::Json j;
    double coverage = 0.0;
    if (map_) {
      try {
        const exploration::MapMessage m = MapMessageOf(*map_);
        const mapper::OccupancyGrid grid = exploration::GridOf(m);
        const sim::ReachableArea reachable = sim::ComputeReachable(world_, world_.options().start);
        // The explorer's map frame is its odometry frame, which starts at the world's start pose
        // in world coordinates: the grid's frame is the map's origin in the world.
        coverage = sim::Coverage(world_, reachable, grid, m.origin);
      } catch (const mapper::InputError& e) {
        ROS_ERROR("rbpf_sim: the last map: %s", e.what());
      }
    }
    j["coverage"] = coverage;
    j["collisions"] = sim_.robot().collisions();
    j["distance_m"] = sim_.robot().distance();
    j["sim_time_s"] = sim_.time();
    j["goals"] = goals_;
    std::ofstream(path) << mapper::WriteJson(j) << "\n";
  }

 private:
  mapper::Pose2 MapToOdom() {
    try {
      return PoseOf(tf_.lookupTransform("map", "odom", ros::Time(0)).transform);
    } catch (const tf2::TransformException&) {
      return {};
    }
  }

  bool PlanFor(const mapper::Pose2& goal) const {
    return !plan_.empty() && (plan_.back() - goal.translation()).norm() < 0.05;
  }

  void OnGoal() {
    const auto g = server_.acceptNewGoal();
    pending_goal_ = PoseOf(g->target_pose.pose);
    pending_ = true;
    pending_steps_ = 0;
    ++goals_;
  }

  void StartGoal(const mapper::Pose2& estimate) {
    pending_ = false;
    std::vector<Eigen::Vector2d> path = plan_;
    if (!PlanFor(pending_goal_)) path = {estimate.translation(), pending_goal_.translation()};
    nav_.SendGoal(pending_goal_, path);
  }

  void OnPreempt() {
    pending_ = false;
    nav_.Cancel();
    server_.setPreempted();
  }

  void OnMap(const nav_msgs::OccupancyGrid::ConstPtr& m) { map_ = m; }

  void OnPlan(const nav_msgs::Path::ConstPtr& p) {
    plan_.clear();
    for (const auto& ps : p->poses) plan_.emplace_back(ps.pose.position.x, ps.pose.position.y);
  }

  void PublishClock(double t) {
    rosgraph_msgs::Clock c;
    c.clock = ros::Time().fromSec(t);
    clock_pub_.publish(c);
  }

  void PublishMount() {
    static_broadcaster_.sendTransform(
        TransformStampedOf(ros::Time().fromSec(0.0), "base_link", "laser",
                           {world_.options().laser.offset_x_m, 0.0, 0.0}));
  }

  // Once per stamp (an odometry sample and a scan may share one).
  void PublishOdometry(double t, const mapper::Pose2& odom, const sim::Twist& v) {
    const ros::Time stamp = ros::Time().fromSec(t);
    if (stamp == last_odom_stamp_) return;
    last_odom_stamp_ = stamp;
    broadcaster_.sendTransform(TransformStampedOf(stamp, "odom", "base_link", odom));
    nav_msgs::Odometry o = OdometryMsgOf(stamp, "odom", "base_link", odom);
    o.twist.twist.linear.x = v.v;
    o.twist.twist.angular.z = v.w;
    odom_pub_.publish(o);
  }

  void PublishScan(const mapper::LaserScan& scan) {
    scan_pub_.publish(LaserScanMsgOf(scan, world_.options().laser.max_range_m, "laser"));
  }

  const sim::World& world_;
  sim::Simulator sim_;
  double rtf_;
  loop::SimNavigation nav_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener listener_;
  tf2_ros::TransformBroadcaster broadcaster_;
  tf2_ros::StaticTransformBroadcaster static_broadcaster_;
  MoveBaseServer server_;
  ros::Publisher clock_pub_, scan_pub_, odom_pub_;
  ros::Subscriber map_sub_, plan_sub_;
  nav_msgs::OccupancyGrid::ConstPtr map_;
  std::vector<Eigen::Vector2d> plan_;
  bool pending_ = false;
  int pending_steps_ = 0;
  mapper::Pose2 pending_goal_;
  long goals_ = 0;
  ros::Time last_odom_stamp_{0, 0};
};

}  // namespace
}  // namespace rbpf::ros_node

int main(int argc, char** argv) {
  ros::init(argc, argv, "rbpf_sim");
  ros::NodeHandle nh, pnh("~");
  try {
    std::string world_path, summary, plan_topic = "/rbpf_explore/plan";
    int seed = 1;
    double rtf = 4.0;
    pnh.param("world", world_path, world_path);
    pnh.param("seed", seed, seed);
    pnh.param("real_time_factor", rtf, rtf);
    pnh.param("summary", summary, summary);
    pnh.param("plan_topic", plan_topic, plan_topic);
    if (world_path.empty()) throw rbpf::mapper::InputError("~world: the world file is required");
    if (!(rtf > 0.0)) throw rbpf::mapper::InputError("~real_time_factor: must be > 0");
    const rbpf::sim::World world = rbpf::sim::LoadWorld(world_path, {});
    rbpf::ros_node::SimNode node(nh, pnh, world, static_cast<std::uint64_t>(seed), rtf, plan_topic);
    node.Run();
    node.WriteSummary(summary);
    return 0;
  } catch (const rbpf::mapper::InputError& e) {
    ROS_FATAL("rbpf_sim: %s", e.what());
    return 2;
  }
}
