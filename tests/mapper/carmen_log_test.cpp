#include "mapper/carmen_log.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "mapper/error.h"
#include "mapper/text.h"

namespace rbpf::mapper {
namespace {

std::string Flaser(int n, const std::string& range, const std::string& ts = "976052857.337530") {
  std::ostringstream s;
  s << "FLASER " << n;
  for (int i = 0; i < n; ++i) s << " " << range;
  s << " 1.0 2.0 0.5 1.1 2.1 0.6 " << ts << " nohost 0.000246";
  return s.str();
}

std::string Reason(const std::string& line) {
  CarmenReader r("/dev/null", {});
  try {
    r.ParseLine(line);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(CarmenLog, ParsesFlaser) {
  CarmenReader r("/dev/null", {});
  const auto s = r.ParseLine(Flaser(180, "1.07"));
  ASSERT_TRUE(s);
  EXPECT_EQ(s->ranges_m.size(), 180u);
  EXPECT_FLOAT_EQ(s->ranges_m[0], 1.07f);
  EXPECT_DOUBLE_EQ(s->odom.x, 1.1);  // the robot (odometry) pose, not the laser pose
  EXPECT_DOUBLE_EQ(s->odom.theta, 0.6);
  EXPECT_EQ(s->timestamp_text, "976052857.337530");
  EXPECT_NEAR(s->angles_rad[0], -M_PI / 2, 1e-6);
  EXPECT_NEAR(s->angles_rad[179], 89.0 * M_PI / 180, 1e-6);
}

TEST(CarmenLog, BeamConventions) {
  const auto c = DefaultBeamAngles(360, BeamAngles::kCarmen);
  EXPECT_NEAR(c.back(), 89.5 * M_PI / 180, 1e-6);
  const auto g = DefaultBeamAngles(180, BeamAngles::kSymmetric);
  EXPECT_NEAR(g.front(), -M_PI / 2, 1e-6);
  EXPECT_NEAR(g[89], -M_PI / 180, 1e-6);
  EXPECT_NEAR(g[90], M_PI / 180, 1e-6);
  EXPECT_NEAR(g.back(), M_PI / 2, 1e-6);
  const auto odd = DefaultBeamAngles(181, BeamAngles::kSymmetric);
  EXPECT_NEAR(odd[90], 0.0, 1e-7);
}

TEST(CarmenLog, LaserOffsetFromParam) {
  CarmenReader r("/dev/null", {});
  r.ParseLine("PARAM robot_frontlaser_offset -0.04 1071078718.462495 merci 1071078718.462494");
  const auto s = r.ParseLine(Flaser(4, "1.0"));
  EXPECT_DOUBLE_EQ(s->robot_T_laser.x, -0.04);
  CarmenReader o("/dev/null", {BeamAngles::kCarmen, 0.1, false});
  o.ParseLine("PARAM robot_frontlaser_offset -0.04 0 h 0");
  EXPECT_DOUBLE_EQ(o.ParseLine(Flaser(4, "1.0"))->robot_T_laser.x, 0.1);
}

TEST(CarmenLog, ParsesRobotLaser1) {
  std::ostringstream l;
  l << "ROBOTLASER1 0 -1.570796 3.141593 0.017453 81.900000 0.010000 0 181";
  for (int i = 0; i < 181; ++i) l << " 2.5";
  l << " 0 1.0 0.0 0.0 0.9 0.0 0.0 0 0 0 0 0 1232658478.161285 zoidberg2 -0.055208";
  CarmenReader r("/dev/null", {});
  const auto s = r.ParseLine(l.str());
  ASSERT_TRUE(s);
  EXPECT_EQ(s->ranges_m.size(), 181u);
  EXPECT_NEAR(s->robot_T_laser.x, 0.1, 1e-12);
  EXPECT_NEAR(s->angles_rad[180], -1.570796 + 180 * 0.017453, 1e-5);
  EXPECT_EQ(s->timestamp_text, "1232658478.161285");
}

TEST(CarmenLog, SkipsCommentsOdomAndUnknownMessages) {
  CarmenReader r("/dev/null", {});
  EXPECT_FALSE(r.ParseLine("# a comment"));
  EXPECT_FALSE(r.ParseLine(""));
  EXPECT_FALSE(r.ParseLine("SYNC tag 1.0 host 1.0"));
  EXPECT_FALSE(r.ParseLine("ODOM 0.0 0.0 -0.002458 0.0 0.0 0.0 976052857.337284 nohost 0.0"));
  EXPECT_EQ(r.odom_read(), 1u);
}

TEST(CarmenLog, EachKindOfBadLine) {
  EXPECT_NE(Reason(Flaser(180, "1.0") + " extra").find("expected 191 tokens, found 192"),
            std::string::npos);
  EXPECT_NE(Reason("FLASER 5 1.0 2.0").find("expected 16 tokens"), std::string::npos);
  EXPECT_NE(Reason("FLASER x 1.0").find("beam count is not a count"), std::string::npos);
  EXPECT_NE(Reason("FLASER").find("missing beam count"), std::string::npos);
  EXPECT_NE(Reason(Flaser(3, "abc")).find("range 0 is not a number"), std::string::npos);
  EXPECT_NE(Reason(Flaser(3, "nan")).find("must be finite"), std::string::npos);
  EXPECT_NE(Reason(Flaser(3, "inf")).find("must be finite"), std::string::npos);
  EXPECT_NE(Reason(Flaser(3, "-1.0")).find("must be finite and in [0, 1e5] m"), std::string::npos);
  EXPECT_NE(Reason(Flaser(3, "1.0", "12:30")).find("ipc_timestamp"), std::string::npos);
  EXPECT_NE(Reason("ODOM 1 2 3").find("expected 10 tokens"), std::string::npos);
  EXPECT_NE(Reason("ROBOTLASER1 0 -1.5 3.1 0.01 80 0.01 0 2 1.0 1.0 0 1 2").find("ROBOTLASER1"),
            std::string::npos);
}

TEST(CarmenLog, StreamCountsBadLinesOrThrowsInStrictMode) {
  const std::string path = ::testing::TempDir() + "/log.clf";
  std::ofstream(path) << Flaser(4, "1.0", "1.0") << "\n"
                      << Flaser(4, "nan", "2.0") << "\n"
                      << Flaser(4, "1.0", "1.5") << "\n";  // time goes backwards: still a scan
  CarmenReader r(path, {});
  int n = 0;
  while (r.Next()) ++n;
  EXPECT_EQ(n, 2);
  EXPECT_EQ(r.malformed(), 1u);
  EXPECT_NE(r.first_malformed().find("log.clf:2: range 0"), std::string::npos)
      << r.first_malformed();
  CarmenReader strict(path, {BeamAngles::kCarmen, std::nullopt, true});
  EXPECT_TRUE(strict.Next());
  EXPECT_THROW(strict.Next(), InputError);
  EXPECT_THROW(CarmenReader("/nonexistent.clf", {}), InputError);
}

// DirectionsOf keeps the last angles' cosines and sines, and recomputes them for other angles.
// A FLASER line with odometry (x, 2.1, 0.6).
std::string FlaserAt(double x) {
  std::ostringstream s;
  s << "FLASER 3 1 1 1 1.0 2.0 0.5 " << x << " 2.1 0.6 976052857.3 nohost 0.1";
  return s.str();
}

TEST(CarmenLog, ImplausiblePosesAndRangesAreMalformed) {
  EXPECT_NE(Reason(FlaserAt(1e9)).find("farther than 1e6 m"), std::string::npos);
  EXPECT_NE(Reason(FlaserAt(-1e308)).find("farther than 1e6 m"), std::string::npos);
  EXPECT_NE(Reason(Flaser(3, "2e5")).find("must be finite and in [0, 1e5] m"), std::string::npos);
  EXPECT_NE(Reason("PARAM robot_frontlaser_offset 1e4").find("outside [-10, 10]"),
            std::string::npos);
  EXPECT_NE(Reason("PARAM robot_front_laser_max -1").find("outside"), std::string::npos);
  EXPECT_EQ(Reason("PARAM robot_frontlaser_offset 0.1"), "");
}

TEST(CarmenLog, AnOdometryJumpIsMalformedAndTheOdometryAfterItIsRebased) {
  CarmenReader r("/dev/null", {});
  EXPECT_DOUBLE_EQ(r.ParseLine(FlaserAt(1.1))->odom.x, 1.1);
  EXPECT_DOUBLE_EQ(r.ParseLine(FlaserAt(1.2))->odom.x, 1.2);
  // A reset to a far frame: the jump is one malformed line, the lines after it go on from 1.2.
  EXPECT_THROW(r.ParseLine(FlaserAt(1001.2)), std::invalid_argument);
  EXPECT_NEAR(r.ParseLine(FlaserAt(1001.5))->odom.x, 1.5, 1e-9);
  EXPECT_NEAR(r.ParseLine(FlaserAt(1001.6))->odom.x, 1.6, 1e-9);
  // One wild line: it and the line jumping back are malformed; the frame is the same after them.
  CarmenReader w("/dev/null", {});
  w.ParseLine(FlaserAt(1.1));
  EXPECT_THROW(w.ParseLine(FlaserAt(1e3)), std::invalid_argument);
  EXPECT_THROW(w.ParseLine(FlaserAt(1.3)), std::invalid_argument);
  EXPECT_NEAR(w.ParseLine(FlaserAt(1.4))->odom.x, 1.2, 1e-9);  // 0.1 on from 1.1 + no motion
  // The limit is the reader's option.
  CarmenReader loose("/dev/null", {BeamAngles::kCarmen, std::nullopt, false, 2000.0});
  loose.ParseLine(FlaserAt(1.1));
  EXPECT_DOUBLE_EQ(loose.ParseLine(FlaserAt(1001.1))->odom.x, 1001.1);
}

TEST(CarmenLog, ALineLongerThanTheBoundIsAnErrorAfterABoundedRead) {
  const std::string path = ::testing::TempDir() + "/long_line.clf";
  {
    std::ofstream out(path);
    out << FlaserAt(1.0) << "\n" << std::string(kMaxLineBytes + 10, 'x') << "\n";
  }
  CarmenReader r(path, {});
  EXPECT_TRUE(r.Next());
  try {
    r.Next();
    FAIL() << "no error for a long line";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("long_line.clf:2: line longer than"), std::string::npos);
  }
}

TEST(LaserScan, DirectionsFollowTheAngles) {
  LaserScan a, b;
  a.angles_rad = {-1.5f, 0.0f, 0.25f};
  b.angles_rad = {0.5f, 1.0f};
  for (const LaserScan* scan : {&a, &b, &b, &a}) {
    const BeamDirections& d = DirectionsOf(*scan);
    ASSERT_EQ(d.cos.size(), scan->angles_rad.size());
    for (size_t i = 0; i < d.cos.size(); ++i) {
      EXPECT_EQ(d.cos[i], std::cos(static_cast<double>(scan->angles_rad[i])));
      EXPECT_EQ(d.sin[i], std::sin(static_cast<double>(scan->angles_rad[i])));
    }
  }
}

}  // namespace
}  // namespace rbpf::mapper
