// Field offsets of the ROS message decoders (io/ros_messages.hpp), on bytes laid out by hand as
// the ROS 1 and CDR serializations place them; and every cut of a message is an error, never a
// read past its end.
#include "camimu/io/ros_messages.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

namespace camimu {
namespace {

// Appends primitives; for CDR each one is aligned to its size, counted after the 4-byte
// encapsulation header (as the decoder must).
struct Bytes {
  explicit Bytes(MessageEncoding e) : enc(e) {
    if (enc == MessageEncoding::cdr) b = {0, 1, 0, 0};
  }
  void align(size_t n) {
    if (enc != MessageEncoding::cdr) return;
    while ((b.size() - 4) % n) b.push_back(0xAB);  // padding bytes the decoder must skip
  }
  template <class T>
  void put(T v) {
    align(sizeof v);
    const size_t k = b.size();
    b.resize(k + sizeof v);
    std::memcpy(&b[k], &v, sizeof v);
  }
  void str(const std::string& s) {
    put<uint32_t>(static_cast<uint32_t>(s.size() + (enc == MessageEncoding::cdr ? 1 : 0)));
    b.insert(b.end(), s.begin(), s.end());
    if (enc == MessageEncoding::cdr) b.push_back(0);
  }
  void header(int32_t sec, uint32_t nsec, const std::string& frame) {
    if (enc == MessageEncoding::ros1) put<uint32_t>(77);  // seq
    put<int32_t>(sec);
    put<uint32_t>(nsec);
    str(frame);
  }
  void f64s(std::initializer_list<double> v) {
    for (double x : v) put<double>(x);
  }
  void zeros(int n) {
    for (int i = 0; i < n; ++i) put<double>(0.0);
  }
  MessageEncoding enc;
  std::vector<uint8_t> b;
};

class RosMessages : public ::testing::TestWithParam<MessageEncoding> {};

TEST_P(RosMessages, ImuFieldsAtTheirOffsets) {
  Bytes m(GetParam());
  m.header(1700000000, 123456789, "imu0x");  // 5 chars: CDR pads 3 bytes before the first double
  m.f64s({0.1, 0.2, 0.3, 0.9});              // orientation (skipped)
  m.zeros(9);
  m.f64s({0.5, -0.25, 0.125});
  m.zeros(9);
  m.f64s({9.75, 0.5, -0.25});
  m.zeros(9);
  const RosImu imu = decode_ros_imu(m.b.data(), m.b.size(), GetParam());
  EXPECT_EQ(imu.header.stamp_ns, 1700000000123456789LL);
  EXPECT_EQ(imu.header.frame_id, "imu0x");
  EXPECT_EQ(imu.angular_velocity, Eigen::Vector3d(0.5, -0.25, 0.125));
  EXPECT_EQ(imu.linear_acceleration, Eigen::Vector3d(9.75, 0.5, -0.25));
  // Every shorter message ends inside some field: an error, not a read past the end.
  for (size_t n = 0; n < m.b.size(); ++n)
    EXPECT_THROW(decode_ros_imu(m.b.data(), n, GetParam()), MessageDecodeError) << n << " bytes";
}

TEST_P(RosMessages, EveryPoseTypeAtItsOffsets) {
  const auto pose_body = [](Bytes& m) { m.f64s({1.0, 2.0, 3.0, 0.0, 0.0, 0.6, 0.8}); };
  struct Case {
    std::string type;
    Bytes bytes;
    std::string child;
  };
  const MessageEncoding e = GetParam();
  std::vector<Case> cases;
  {
    Bytes m(e);
    m.header(5, 6, "world");
    pose_body(m);
    cases.push_back({"geometry_msgs/PoseStamped", m, ""});
  }
  {
    Bytes m(e);
    m.header(5, 6, "world");
    pose_body(m);
    m.zeros(36);
    cases.push_back({"geometry_msgs/PoseWithCovarianceStamped", m, ""});
  }
  {
    Bytes m(e);
    m.header(5, 6, "world");
    m.str("cam0");
    pose_body(m);
    cases.push_back({"geometry_msgs/TransformStamped", m, "cam0"});
  }
  {
    Bytes m(e);
    m.header(5, 6, "world");
    m.str("cam_0");
    pose_body(m);
    m.zeros(36 + 6 + 36);
    cases.push_back({"nav_msgs/Odometry", m, "cam_0"});
  }
  for (const Case& c : cases) {
    const std::vector<RosPose> poses = decode_ros_poses(c.type, c.bytes.b.data(), c.bytes.b.size(), e);
    ASSERT_EQ(poses.size(), 1u) << c.type;
    const RosPose& p = poses[0];
    EXPECT_EQ(p.header.stamp_ns, 5000000006LL) << c.type;
    EXPECT_EQ(p.header.frame_id, "world") << c.type;
    EXPECT_EQ(p.child_frame_id, c.child) << c.type;
    EXPECT_EQ(p.position, Eigen::Vector3d(1.0, 2.0, 3.0)) << c.type;
    EXPECT_EQ(p.qx, 0.0);
    EXPECT_EQ(p.qz, 0.6) << c.type;
    EXPECT_EQ(p.qw, 0.8) << c.type;
    for (size_t n = 0; n < c.bytes.b.size(); ++n)
      EXPECT_THROW(decode_ros_poses(c.type, c.bytes.b.data(), n, e), MessageDecodeError) << c.type << " " << n;
  }
}

TEST_P(RosMessages, TfMessageHoldsEveryTransform) {
  Bytes m(GetParam());
  m.put<uint32_t>(2);
  m.header(1, 2, "world");
  m.str("base");
  m.f64s({0.125, -0.25, 0.5, 0.0, 0.0, 0.6, 0.8});
  m.header(1, 3, "world");
  m.str("cam0");
  m.f64s({1.0, 2.0, 3.0, 0.0, 0.0, 0.0, 1.0});
  const std::vector<RosPose> poses = decode_ros_poses("tf2_msgs/TFMessage", m.b.data(), m.b.size(), GetParam());
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_EQ(poses[0].child_frame_id, "base");
  EXPECT_EQ(poses[0].position, Eigen::Vector3d(0.125, -0.25, 0.5));
  EXPECT_EQ(poses[1].header.stamp_ns, 1000000003LL);
  EXPECT_EQ(poses[1].child_frame_id, "cam0");
  EXPECT_EQ(poses[1].qw, 1.0);
  for (size_t n = 0; n < m.b.size(); ++n)
    EXPECT_THROW(decode_ros_poses("tf2_msgs/TFMessage", m.b.data(), n, GetParam()), MessageDecodeError) << n;
  // A count far beyond the bytes is refused before anything is allocated.
  Bytes huge(GetParam());
  huge.put<uint32_t>(0xFFFFFFFFu);
  EXPECT_THROW(decode_ros_poses("tf2_msgs/TFMessage", huge.b.data(), huge.b.size(), GetParam()), MessageDecodeError);
}

INSTANTIATE_TEST_SUITE_P(Encodings, RosMessages, ::testing::Values(MessageEncoding::ros1, MessageEncoding::cdr),
                         [](const auto& info) { return info.param == MessageEncoding::ros1 ? "Ros1" : "Cdr"; });

TEST(RosMessagesCdr, BigEndianAndBadEncapsulation) {
  // PoseStamped in big-endian CDR: {0x00, 0x00} encapsulation, every primitive byte-swapped.
  std::vector<uint8_t> b = {0, 0, 0, 0};
  const auto put_be = [&b](const void* v, size_t n) {
    while ((b.size() - 4) % n) b.push_back(0);
    const auto* p = static_cast<const uint8_t*>(v);
    for (size_t i = 0; i < n; ++i) b.push_back(p[n - 1 - i]);
  };
  const int32_t sec = 7;
  const uint32_t nsec = 8, len = 1;
  put_be(&sec, 4);
  put_be(&nsec, 4);
  put_be(&len, 4);
  b.push_back(0);  // "" + NUL
  for (double x : {1.0, 2.0, 3.0, 0.0, 0.0, 0.0, 1.0}) put_be(&x, 8);
  const RosPose p = decode_ros_poses("geometry_msgs/PoseStamped", b.data(), b.size(), MessageEncoding::cdr)[0];
  EXPECT_EQ(p.header.stamp_ns, 7000000008LL);
  EXPECT_EQ(p.position, Eigen::Vector3d(1.0, 2.0, 3.0));
  EXPECT_EQ(p.qw, 1.0);
  b[0] = 1;  // not plain CDR (e.g. PL_CDR)
  EXPECT_THROW(decode_ros_poses("geometry_msgs/PoseStamped", b.data(), b.size(), MessageEncoding::cdr),
               MessageDecodeError);
  EXPECT_THROW(decode_ros_poses("sensor_msgs/Imu", b.data(), b.size(), MessageEncoding::cdr), MessageDecodeError);
}

TEST(RosMessagesTypes, Ros2NamesLoseTheirMsgPart) {
  EXPECT_EQ(ros_type_name("sensor_msgs/msg/Imu"), "sensor_msgs/Imu");
  EXPECT_EQ(ros_type_name("tf2_msgs/TFMessage"), "tf2_msgs/TFMessage");
}

}  // namespace
}  // namespace camimu
