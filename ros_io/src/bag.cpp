// The ROS bag adapter (ros_io/bag.h): rosbag_storage's Bag and View, sensor_msgs/LaserScan,
// nav_msgs/Odometry and tf2_msgs/TFMessage. The only file that includes ROS headers for bags.
#include "ros_io/bag.h"

#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/LaserScan.h>
#include <signal.h>
#include <sys/wait.h>
#include <tf2_msgs/TFMessage.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <utility>
#include <vector>

#include "mapper/carmen_log.h"
#include "mapper/error.h"
#include "ros_io/messages.h"

namespace rbpf::ros_io {

using mapper::InputError;
using mapper::Pose2;

namespace {

// ROS frame names may carry a leading '/' (tf1 style).
std::string Frame(const std::string& f) { return !f.empty() && f[0] == '/' ? f.substr(1) : f; }

// Finite, and inside `box` [m] (as the CARMEN reader bounds its coordinates: no robot's odometry
// leaves a 1000 km box, no laser sits 10 m from the robot's centre).
bool Plausible(const Pose2& p, double box = mapper::kMaxPlausibleCoordinate) {
  return std::isfinite(p.theta) && std::abs(p.x) <= box && std::abs(p.y) <= box;
}

// The bag's time of a message stamped `t` (a bag holds no time before ros::TIME_MIN).
ros::Time BagTime(const ros::Time& t) { return std::max(t, ros::TIME_MIN); }

// The data type of `topic` in the bag, empty when the bag has no such topic.
std::string TypeOf(rosbag::Bag& bag, const std::string& topic) {
  rosbag::View view(bag, rosbag::TopicQuery(topic));
  for (const rosbag::ConnectionInfo* c : view.getConnections()) return c->datatype;
  return "";
}

}  // namespace

Pose2 Interpolate(const Pose2& a, double ta, const Pose2& b, double tb, double t) {
  if (!(tb > ta)) return a;
  const double f = (t - ta) / (tb - ta);
  return {a.x + f * (b.x - a.x), a.y + f * (b.y - a.y),
          mapper::NormalizeAngle(a.theta + f * mapper::NormalizeAngle(b.theta - a.theta))};
}

namespace {

// The reader proper, in the process that reads the bag (see BagReader::Impl).
struct DirectReader {
  void Open(const std::string& path, const BagReaderOptions& options);
  std::optional<mapper::LaserScan> Next();

  std::string path;
  BagReaderOptions options;
  rosbag::Bag bag;
  std::unique_ptr<rosbag::View> scans;
  rosbag::View::iterator next;
  std::size_t total = 0, seen = 0, read = 0, malformed = 0, odom_read = 0;
  std::string first_malformed;
  std::vector<std::pair<double, Pose2>> odom;  // stamp order
  std::map<std::string, Pose2> base_T;         // base_frame -> child frame
  std::optional<mapper::OdometryJumps> jumps;

  void Skip(const std::string& why) {
    const std::string where = path + ": " + why;
    if (options.strict) throw InputError(where);
    if (malformed++ == 0) first_malformed = where;
  }

  void ReadTransforms(const std::string& topic, bool odometry) {
    const std::string type = TypeOf(bag, topic);
    if (type.empty()) return;
    if (type != "tf2_msgs/TFMessage")
      throw InputError(path + ": topic " + topic + " is " + type + ", not tf2_msgs/TFMessage");
    const std::string odom_frame = Frame(options.topics.odom_frame);
    const std::string base = Frame(options.topics.base_frame);
    rosbag::View view(bag, rosbag::TopicQuery(topic));
    for (const rosbag::MessageInstance& m : view) {
      const auto msg = m.instantiate<tf2_msgs::TFMessage>();
      if (!msg) continue;
      for (const geometry_msgs::TransformStamped& t : msg->transforms) {
        const std::string parent = Frame(t.header.frame_id), child = Frame(t.child_frame_id);
        const Pose2 p = PoseOf(t.transform);
        if (!Plausible(p)) continue;
        if (parent == base && !base_T.count(child) && Plausible(p, 10.0)) base_T[child] = p;
        if (odometry && parent == odom_frame && child == base) {
          odom.emplace_back(t.header.stamp.toSec(), p);
          ++odom_read;
        }
      }
    }
  }

  void ReadOdometry() {
    const std::string& topic = options.topics.odom;
    const std::string type = TypeOf(bag, topic);
    if (type.empty()) throw InputError(path + ": no topic " + topic + " (the odometry)");
    if (type != "nav_msgs/Odometry")
      throw InputError(path + ": topic " + topic + " is " + type + ", not nav_msgs/Odometry");
    rosbag::View view(bag, rosbag::TopicQuery(topic));
    for (const rosbag::MessageInstance& m : view) {
      const auto msg = m.instantiate<nav_msgs::Odometry>();
      if (!msg) continue;
      const Pose2 pose = PoseOf(msg->pose.pose);
      if (!Plausible(pose)) continue;
      odom.emplace_back(msg->header.stamp.toSec(), pose);
      ++odom_read;
    }
  }

  // The odometry pose at `t`, or nullopt with the reason.
  std::optional<Pose2> OdometryAt(double t, std::string* why) const {
    const auto after =
        std::lower_bound(odom.begin(), odom.end(), t,
                         [](const std::pair<double, Pose2>& o, double v) { return o.first < v; });
    if (after != odom.end() && after->first == t) return after->second;
    if (after == odom.begin() || after == odom.end()) {
      *why = "no odometry around the scan at " + StampText(t) + " s";
      return std::nullopt;
    }
    const auto before = after - 1;
    if (after->first - before->first > options.max_odometry_gap_s) {
      *why = "the odometry around the scan at " + StampText(t) + " s is " +
             StampText(after->first - before->first) + " s apart";
      return std::nullopt;
    }
    return Interpolate(before->second, before->first, after->second, after->first, t);
  }
};

void DirectReader::Open(const std::string& file, const BagReaderOptions& opts) {
  DirectReader& m = *this;
  m.path = file;
  m.options = opts;
  m.jumps.emplace(opts.max_odometry_step_m);
  m.options = options;
  try {
    m.bag.open(file, rosbag::bagmode::Read);
  } catch (const std::exception& e) {
    throw InputError(file + ": cannot read as a ROS bag (" + e.what() + ")");
  }
  try {
    const std::string scan_type = TypeOf(m.bag, opts.topics.scan);
    if (scan_type.empty()) throw InputError(file + ": no topic " + opts.topics.scan);
    if (scan_type != "sensor_msgs/LaserScan")
      throw InputError(file + ": topic " + opts.topics.scan + " is " + scan_type +
                       ", not sensor_msgs/LaserScan");
    const bool tf_odometry = opts.topics.odom == "tf";
    if (!tf_odometry) m.ReadOdometry();
    m.ReadTransforms("/tf_static", false);
    m.ReadTransforms("/tf", tf_odometry);
    if (m.odom.empty())
      throw InputError(file + ": no odometry (" +
                       (tf_odometry ? "no transform " + opts.topics.odom_frame + " -> " +
                                          opts.topics.base_frame + " on /tf"
                                    : "no message on " + opts.topics.odom) +
                       ")");
    std::stable_sort(m.odom.begin(), m.odom.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    m.scans = std::make_unique<rosbag::View>(m.bag, rosbag::TopicQuery(opts.topics.scan));
    m.total = m.scans->size();
    m.next = m.scans->begin();
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {  // ros::Exception, or a corrupt length's bad_alloc
    throw InputError(file + ": cannot read as a ROS bag (" + e.what() + ")");
  }
}

std::optional<mapper::LaserScan> DirectReader::Next() {
  DirectReader& m = *this;
  try {
    while (m.next != m.scans->end()) {
      const rosbag::MessageInstance& mi = *m.next;
      const auto msg = mi.instantiate<sensor_msgs::LaserScan>();
      ++m.next;
      ++m.seen;
      if (!msg) continue;
      const double t = msg->header.stamp.toSec();
      const std::string at = "scan at " + StampText(t) + " s";
      const std::size_t n = msg->ranges.size();
      if (n == 0 || !std::isfinite(msg->angle_min) || !std::isfinite(msg->angle_increment) ||
          !(msg->range_max > 0.0f) || msg->range_max > mapper::kMaxPlausibleRange ||
          std::abs(msg->angle_min) > 4.0 * M_PI || std::abs(msg->angle_increment) > M_PI) {
        m.Skip(at +
               ": no beams, or angle_min, angle_increment or range_max not finite or out of "
               "range");
        continue;
      }
      std::string why;
      const std::optional<Pose2> pose = m.OdometryAt(t, &why);
      if (!pose) {
        m.Skip(why);
        continue;
      }
      mapper::LaserScan jumped;
      jumped.odom = *pose;
      try {
        m.jumps->Check(&jumped);
      } catch (const std::invalid_argument& e) {
        m.Skip(at + ": " + e.what());
        continue;
      }
      const std::string frame = Frame(msg->header.frame_id);
      Pose2 robot_T_laser;
      if (frame != Frame(m.options.topics.base_frame)) {
        const auto it = m.base_T.find(frame);
        if (it == m.base_T.end())
          throw InputError(m.path + ": no transform " + m.options.topics.base_frame + " -> " +
                           frame + " (the laser's mounting) on /tf_static or /tf");
        robot_T_laser = it->second;
      }
      mapper::LaserScan scan = ScanOf(*msg, jumped.odom, robot_T_laser);
      ++m.read;
      return scan;
    }
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {  // ros::Exception, or a corrupt length's bad_alloc
    throw InputError(m.path + ": a corrupt message in the bag (" + e.what() + ")");
  }
  return std::nullopt;
}

}  // namespace

// BagReader reads the bag in a child process and takes the scans over a pipe: rosbag_storage
// trusts the offsets of a bag's index and reads out of bounds on a corrupt one (a segmentation
// fault in Bag::readHeaderFromBuffer), which must end in an error message, not a crash. The child
// is forked in the constructor, before the caller starts threads of its own; records on the pipe:
// 'R' total (opened), 'S' seen scan (a scan), 'D' read malformed odom_read first (done),
// 'E' message (an InputError).
namespace {

class Pipe {
 public:
  explicit Pipe(int fd) : fd_(fd) {}
  void Put(const void* p, std::size_t n) {
    const char* c = static_cast<const char*>(p);
    while (n > 0) {
      const ssize_t k = ::write(fd_, c, n);
      if (k < 0 && errno == EINTR) continue;
      if (k <= 0) ::_exit(3);  // the reading side is gone
      c += k;
      n -= static_cast<std::size_t>(k);
    }
  }
  template <typename T>
  void Put(const T& v) {
    Put(&v, sizeof v);
  }
  void PutString(const std::string& s) {
    Put(static_cast<std::uint64_t>(s.size()));
    Put(s.data(), s.size());
  }
  template <typename T>
  void PutVector(const std::vector<T>& v) {
    Put(static_cast<std::uint64_t>(v.size()));
    Put(v.data(), v.size() * sizeof(T));
  }
  // False at the end of the stream (or on an error).
  bool Get(void* p, std::size_t n) {
    char* c = static_cast<char*>(p);
    while (n > 0) {
      const ssize_t k = ::read(fd_, c, n);
      if (k < 0 && errno == EINTR) continue;
      if (k <= 0) return false;
      c += k;
      n -= static_cast<std::size_t>(k);
    }
    return true;
  }
  template <typename T>
  bool Get(T* v) {
    return Get(v, sizeof *v);
  }
  bool GetString(std::string* s) {
    std::uint64_t n = 0;
    if (!Get(&n) || n > (std::uint64_t{1} << 32)) return false;
    s->resize(n);
    return Get(s->data(), n);
  }
  template <typename T>
  bool GetVector(std::vector<T>* v) {
    std::uint64_t n = 0;
    if (!Get(&n) || n > (std::uint64_t{1} << 30)) return false;
    v->resize(n);
    return Get(v->data(), n * sizeof(T));
  }

 private:
  int fd_;
};

void PutPose(Pipe& p, const Pose2& q) {
  p.Put(q.x);
  p.Put(q.y);
  p.Put(q.theta);
}
bool GetPose(Pipe& p, Pose2* q) { return p.Get(&q->x) && p.Get(&q->y) && p.Get(&q->theta); }

// The child: reads the bag and sends what it reads; never returns.
[[noreturn]] void ServeBag(int fd, const std::string& path, const BagReaderOptions& options) {
  Pipe out(fd);
  try {
    DirectReader r;
    r.Open(path, options);
    out.Put('R');
    out.Put(static_cast<std::uint64_t>(r.total));
    while (std::optional<mapper::LaserScan> s = r.Next()) {
      out.Put('S');
      out.Put(static_cast<std::uint64_t>(r.seen));
      out.Put(s->timestamp_s);
      out.PutString(s->timestamp_text);
      PutPose(out, s->odom);
      PutPose(out, s->robot_T_laser);
      out.Put(s->max_range_m);
      out.PutVector(s->angles_rad);
      out.PutVector(s->ranges_m);
    }
    out.Put('D');
    out.Put(static_cast<std::uint64_t>(r.read));
    out.Put(static_cast<std::uint64_t>(r.malformed));
    out.Put(static_cast<std::uint64_t>(r.odom_read));
    out.PutString(r.first_malformed);
  } catch (const std::exception& e) {
    out.Put('E');
    out.PutString(e.what());
  }
  ::close(fd);
  ::_exit(0);
}

}  // namespace

struct BagReader::Impl {
  std::string path;
  pid_t child = -1;
  int fd = -1;
  bool done = false;
  std::size_t total = 0, seen = 0, read = 0, malformed = 0, odom_read = 0;
  std::string first_malformed;

  // Reads the next record's tag; throws InputError for 'E' and for a reader that died.
  char Tag() {
    Pipe in(fd);
    char tag = 0;
    if (!in.Get(&tag)) Died();
    if (tag == 'E') {
      std::string message;
      if (!in.GetString(&message)) Died();
      Finish();
      throw InputError(message);
    }
    return tag;
  }
  [[noreturn]] void Died() {
    const int status = Finish();
    if (WIFSIGNALED(status))
      throw InputError(path + ": the bag reader died of signal " +
                       std::to_string(WTERMSIG(status)) + " on this file (a corrupt bag?)");
    throw InputError(path + ": the bag reader ended without an answer (status " +
                     std::to_string(status) + ")");
  }
  // Closes the pipe and reaps the child; returns its wait status.
  int Finish() {
    done = true;
    if (fd >= 0) ::close(fd), fd = -1;
    int status = 0;
    if (child > 0) {
      while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
      }
      child = -1;
    }
    return status;
  }
};

BagReader::BagReader(const std::string& path, const BagReaderOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.path = path;
  int fds[2];
  if (::pipe(fds) != 0) throw InputError(path + ": cannot make a pipe for the bag reader");
  std::fflush(nullptr);
  m.child = ::fork();
  if (m.child < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw InputError(path + ": cannot start the bag reader (fork failed)");
  }
  if (m.child == 0) {
    ::close(fds[0]);
    ServeBag(fds[1], path, options);
  }
  ::close(fds[1]);
  m.fd = fds[0];
  if (m.Tag() != 'R') m.Died();
  std::uint64_t total = 0;
  if (!Pipe(m.fd).Get(&total)) m.Died();
  m.total = total;
}

BagReader::~BagReader() {
  if (impl_->child > 0) ::kill(impl_->child, SIGKILL);
  impl_->Finish();
}

std::optional<mapper::LaserScan> BagReader::Next() {
  Impl& m = *impl_;
  if (m.done) return std::nullopt;
  const char tag = m.Tag();
  Pipe in(m.fd);
  if (tag == 'D') {
    std::uint64_t read = 0, malformed = 0, odom_read = 0;
    if (!in.Get(&read) || !in.Get(&malformed) || !in.Get(&odom_read) ||
        !in.GetString(&m.first_malformed))
      m.Died();
    m.malformed = malformed;
    m.odom_read = odom_read;
    m.Finish();
    return std::nullopt;
  }
  if (tag != 'S') m.Died();
  mapper::LaserScan s;
  std::uint64_t seen = 0;
  if (!in.Get(&seen) || !in.Get(&s.timestamp_s) || !in.GetString(&s.timestamp_text) ||
      !GetPose(in, &s.odom) || !GetPose(in, &s.robot_T_laser) || !in.Get(&s.max_range_m) ||
      !in.GetVector(&s.angles_rad) || !in.GetVector(&s.ranges_m))
    m.Died();
  m.seen = seen;
  ++m.read;
  return s;
}

std::size_t BagReader::scans_read() const { return impl_->read; }
double BagReader::Fraction() {
  return impl_->total ? static_cast<double>(impl_->seen) / static_cast<double>(impl_->total) : 1.0;
}
std::size_t BagReader::malformed() const { return impl_->malformed; }
const std::string& BagReader::first_malformed() const { return impl_->first_malformed; }
std::size_t BagReader::odom_read() const { return impl_->odom_read; }

struct BagWriter::Impl {
  rosbag::Bag bag;
  BagTopics topics;
  bool open = false, mounted = false;
};

BagWriter::BagWriter(const std::string& path, const BagTopics& topics)
    : impl_(std::make_unique<Impl>()) {
  impl_->topics = topics;
  try {
    impl_->bag.open(path, rosbag::bagmode::Write);
  } catch (const std::exception& e) {
    throw InputError(path + ": cannot write a ROS bag (" + e.what() + ")");
  }
  impl_->open = true;
}

BagWriter::~BagWriter() {
  try {
    Close();
  } catch (...) {
  }
}

void BagWriter::Close() {
  if (!impl_->open) return;
  impl_->open = false;
  impl_->bag.close();
}

void BagWriter::Write(const mapper::LaserScan& scan, double range_max_m) {
  Impl& m = *impl_;
  const BagTopics& tp = m.topics;
  const ros::Time stamp = ros::Time().fromSec(std::max(0.0, scan.timestamp_s));
  const ros::Time when = BagTime(stamp);
  if (!m.mounted) {
    tf2_msgs::TFMessage mount;
    mount.transforms.push_back(
        TransformStampedOf(stamp, tp.base_frame, tp.laser_frame, scan.robot_T_laser));
    m.bag.write("/tf_static", when, mount);
    m.mounted = true;
  }
  m.bag.write(tp.odom == "tf" ? "/odom" : tp.odom, when,
              OdometryMsgOf(stamp, tp.odom_frame, tp.base_frame, scan.odom));
  tf2_msgs::TFMessage tf;
  tf.transforms.push_back(TransformStampedOf(stamp, tp.odom_frame, tp.base_frame, scan.odom));
  m.bag.write("/tf", when, tf);

  const sensor_msgs::LaserScan s = LaserScanMsgOf(scan, range_max_m, tp.laser_frame);
  m.bag.write(tp.scan, when, s);
}

}  // namespace rbpf::ros_io
