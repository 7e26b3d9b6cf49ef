// ROS bags in and out (ros_io/bag.cpp): the odometry interpolation against its closed form, a
// bag written by hand (odometry between the scans, on a topic or on /tf, the laser's mounting on
// /tf_static, invalid readings) read back, the scans of a simulated run read from its bag and
// from its CARMEN log, and bad bags as input errors.
#include "ros_io/bag.h"

#include <geometry_msgs/TransformStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_msgs/TFMessage.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "mapper/carmen_log.h"
#include "mapper/error.h"
#include "sim/carmen_writer.h"
#include "sim/sim_test_util.h"
#include "sim/simulator.h"
#include "sim/world.h"

namespace rbpf::ros_io {
namespace {

using mapper::Pose2;

geometry_msgs::Quaternion Yaw(double yaw) {
  geometry_msgs::Quaternion q;
  q.z = std::sin(0.5 * yaw);
  q.w = std::cos(0.5 * yaw);
  return q;
}

TEST(Interpolate, IsLinearInPositionAndTakesTheShorterArc) {
  const Pose2 a{1.0, 2.0, 3.0}, b{3.0, -2.0, -3.0};  // -3 is 0.283 rad on from 3 through pi
  const Pose2 p = Interpolate(a, 10.0, b, 14.0, 11.0);
  EXPECT_NEAR(p.x, 1.5, 1e-12);
  EXPECT_NEAR(p.y, 1.0, 1e-12);
  EXPECT_NEAR(p.theta, mapper::NormalizeAngle(3.0 + 0.25 * (2.0 * M_PI - 6.0)), 1e-12);
  EXPECT_EQ(Interpolate(a, 10.0, b, 14.0, 10.0).x, a.x);
  EXPECT_NEAR(Interpolate(a, 10.0, b, 14.0, 14.0).theta, b.theta, 1e-12);
}

// A bag as a robot records it: odometry at 50 Hz off the scans' stamps, the laser mounted 0.2 m
// ahead and turned 0.1 rad, and a scan with NaN, +inf, too short and too long readings.
std::string HandWrittenBag(const std::string& dir, bool odometry_on_tf) {
  const std::string path = dir + "/hand.bag";
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  tf2_msgs::TFMessage mount;
  geometry_msgs::TransformStamped m;
  m.header.stamp = ros::Time(1.0);
  m.header.frame_id = "base_link";
  m.child_frame_id = "laser";
  m.transform.translation.x = 0.2;
  m.transform.rotation = Yaw(0.1);
  mount.transforms.push_back(m);
  bag.write("/tf_static", ros::Time(1.0), mount);
  for (int k = 0; k <= 100; ++k) {  // 1 s to 3 s, x = t, theta = 0.5 t
    const double t = 1.0 + 0.02 * k;
    if (odometry_on_tf) {
      tf2_msgs::TFMessage tf;
      geometry_msgs::TransformStamped o;
      o.header.stamp = ros::Time(t);
      o.header.frame_id = "/odom";  // tf1 style
      o.child_frame_id = "base_link";
      o.transform.translation.x = t;
      o.transform.rotation = Yaw(0.5 * t);
      tf.transforms.push_back(o);
      bag.write("/tf", ros::Time(t), tf);
    } else {
      nav_msgs::Odometry o;
      o.header.stamp = ros::Time(t);
      o.pose.pose.position.x = t;
      o.pose.pose.orientation = Yaw(0.5 * t);
      bag.write("/odom", ros::Time(t), o);
    }
  }
  for (const double t : {0.5, 1.505, 2.25, 3.5}) {  // the first and the last have no odometry
    sensor_msgs::LaserScan s;
    s.header.stamp = ros::Time(t);
    s.header.frame_id = "laser";
    s.angle_min = -1.0f;
    s.angle_increment = 0.5f;
    s.range_min = 0.1f;
    s.range_max = 8.0f;
    s.ranges = {1.0f, std::numeric_limits<float>::quiet_NaN(),
                std::numeric_limits<float>::infinity(), 0.05f, 9.0f};
    bag.write("/scan", ros::Time(t), s);
  }
  return path;
}

TEST(BagReader, InterpolatesTheOdometryAndReadsTheMountingAndTheReadings) {
  const std::string dir = sim::testing::TempDir("bag_hand");
  for (const bool on_tf : {false, true}) {
    BagReaderOptions o;
    if (on_tf) o.topics.odom = "tf";
    BagReader reader(HandWrittenBag(dir, on_tf), o);
    std::vector<mapper::LaserScan> scans;
    while (auto s = reader.Next()) scans.push_back(*s);
    ASSERT_EQ(scans.size(), 2u) << on_tf;
    EXPECT_EQ(reader.malformed(), 2u);  // 0.5 s and 3.5 s: no odometry around them
    EXPECT_NE(reader.first_malformed().find("no odometry around the scan at 0.500000 s"),
              std::string::npos)
        << reader.first_malformed();
    EXPECT_EQ(reader.odom_read(), 101u);
    for (const auto& s : scans) {
      const double t = s.timestamp_s;
      EXPECT_NEAR(s.odom.x, t, 1e-9) << t;  // linear between the 50 Hz messages
      EXPECT_NEAR(s.odom.theta, 0.5 * t, 1e-9) << t;
      EXPECT_NEAR(s.robot_T_laser.x, 0.2, 1e-12);
      EXPECT_NEAR(s.robot_T_laser.theta, 0.1, 1e-12);
      EXPECT_EQ(s.max_range_m, 8.0);
      ASSERT_EQ(s.ranges_m.size(), 5u);
      EXPECT_EQ(s.ranges_m[0], 1.0f);
      EXPECT_EQ(s.ranges_m[1], 0.0f);  // NaN: no reading
      EXPECT_EQ(s.ranges_m[2], 8.0f);  // +inf: no return
      EXPECT_EQ(s.ranges_m[3], 0.0f);  // below range_min
      EXPECT_EQ(s.ranges_m[4], 8.0f);  // above range_max
      EXPECT_FLOAT_EQ(s.angles_rad[4], 1.0f);
    }
    EXPECT_EQ(scans[0].timestamp_text, "1.505000");
  }
}

TEST(BagReader, StrictModeMakesTheFirstUnusableScanAnError) {
  const std::string dir = sim::testing::TempDir("bag_strict");
  BagReaderOptions o;
  o.strict = true;
  BagReader reader(HandWrittenBag(dir, false), o);
  EXPECT_THROW(reader.Next(), mapper::InputError);
}

TEST(BagReader, BadBagsAreInputErrorsNamingTheFileAndWhat) {
  const std::string dir = sim::testing::TempDir("bag_bad");
  const auto message = [](const std::string& path, const BagReaderOptions& o) {
    try {
      BagReader r(path, o);
      while (r.Next()) {
      }
    } catch (const mapper::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string text = dir + "/not.bag";
  std::ofstream(text) << "not a bag\n";
  EXPECT_NE(message(text, {}).find("not.bag: cannot read as a ROS bag"), std::string::npos);
  EXPECT_NE(message(dir + "/missing.bag", {}).find("missing.bag: cannot read"), std::string::npos);
  const std::string hand = HandWrittenBag(dir, false);
  BagReaderOptions o;
  o.topics.scan = "/base_scan";
  EXPECT_NE(message(hand, o).find("no topic /base_scan"), std::string::npos);
  o = {};
  o.topics.scan = "/odom";
  EXPECT_NE(message(hand, o).find("is nav_msgs/Odometry, not sensor_msgs/LaserScan"),
            std::string::npos);
  o = {};
  o.topics.odom = "tf";  // the hand bag's /tf has no odom -> base_link
  EXPECT_NE(message(hand, o).find("no transform odom -> base_link on /tf"), std::string::npos);
  o = {};
  o.topics.base_frame = "base_footprint";
  o.topics.odom = "tf";
  EXPECT_NE(message(HandWrittenBag(dir, true), o).find("no odometry"), std::string::npos);
}

// A corrupt bag never takes the caller down: one byte in every 1/500 of a bag set to 0xff in
// turn, reading it ends in scans or an InputError. rosbag_storage itself reads out of bounds on
// some of these (a corrupt index offset); the reader's child process dies of it, and the caller
// gets the error.
TEST(BagReader, EveryCorruptByteEndsInScansOrAnInputError) {
  const std::string dir = sim::testing::TempDir("bag_corrupt");
  const std::string good = HandWrittenBag(dir, false);
  std::ifstream in(good, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 1000u);
  const std::string bad = dir + "/corrupt.bag";
  size_t errors = 0, died = 0, read = 0;
  const size_t stride = bytes.size() / 499;  // about 500 bags
  size_t bags = 0;
  for (size_t i = 0; i < bytes.size(); i += stride, ++bags) {
    std::string b = bytes;
    b[i] = static_cast<char>(0xff);
    std::ofstream(bad, std::ios::binary | std::ios::trunc) << b;
    try {
      BagReader r(bad, {});
      while (r.Next()) ++read;
    } catch (const mapper::InputError& e) {
      ++errors;
      died += std::string(e.what()).find("died of signal") != std::string::npos;
    }
  }
  EXPECT_GT(errors, 0u);
  EXPECT_GT(read, 0u);
  std::printf("%zu corrupt bags: %zu errors, %zu of them the reader dying, %zu scans read\n", bags,
              errors, died, read);
}

// One simulated run written both ways, the bag with the log's beam angles (as rbpf-sim --bag
// writes it): every scan read from the bag equals the one read from the CARMEN log, bit for bit
// in the ranges and the stamps' text, to 1e-12 in the poses (through quaternions), and to two
// float ulps in the beam angles: LaserScan's float angle_increment cannot hold a step such as
// pi/180 exactly, so about a third of the beams come back one ulp (<= 1.2e-7 rad) off.
TEST(BagWriter, ASimulatedRunReadsBackAsItsCarmenLog) {
  const std::string dir = sim::testing::TempDir("bag_sim");
  for (const std::string world_name : {"tiny", "house"}) {
    const sim::World world =
        sim::LoadWorld(std::string(RBPF_SOURCE_DIR) + "/worlds/" + world_name + "/world.yaml", {});
    sim::Simulator s(world, 1);
    sim::CarmenLogWriter log(world.options().laser, {});
    {
      BagWriter bag(dir + "/run.bag");
      for (int k = 0; k < 400; ++k) {
        const sim::StepOutput out = s.Step({0.2, 0.1});
        if (out.odometry) log.Odometry(*out.odometry);
        if (!out.scan) continue;
        log.Scan(*out.scan);
        mapper::LaserScan as_logged = out.scan->scan;  // as rbpf-sim --bag writes it
        as_logged.angles_rad = log.logged_angles();
        bag.Write(as_logged, world.options().laser.max_range_m);
      }
    }
    std::ofstream(dir + "/run.clf") << log.text();
    mapper::CarmenReader carmen(dir + "/run.clf", {});
    BagReader bag(dir + "/run.bag", {});
    size_t n = 0;
    while (auto a = carmen.Next()) {
      const auto b = bag.Next();
      ASSERT_TRUE(b.has_value()) << n;
      EXPECT_EQ(a->timestamp_text, b->timestamp_text) << n;
      EXPECT_EQ(a->ranges_m, b->ranges_m) << n;
      EXPECT_NEAR(a->odom.x, b->odom.x, 1e-12) << n;
      EXPECT_NEAR(a->odom.y, b->odom.y, 1e-12) << n;
      EXPECT_NEAR(a->odom.theta, b->odom.theta, 1e-12) << n;
      EXPECT_NEAR(a->robot_T_laser.x, b->robot_T_laser.x, 1e-12) << n;
      EXPECT_NEAR(a->robot_T_laser.theta, b->robot_T_laser.theta, 1e-12) << n;
      EXPECT_EQ(a->max_range_m, b->max_range_m) << n;
      ASSERT_EQ(a->angles_rad.size(), b->angles_rad.size());
      for (size_t i = 0; i < a->angles_rad.size(); ++i)
        EXPECT_NEAR(a->angles_rad[i], b->angles_rad[i], 2.4e-7)
            << world_name << " " << n << " " << i;
      ++n;
    }
    EXPECT_FALSE(bag.Next().has_value());
    EXPECT_GE(n, 20u) << world_name;
  }
}

}  // namespace
}  // namespace rbpf::ros_io
