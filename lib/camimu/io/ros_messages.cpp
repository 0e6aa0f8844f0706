#include "camimu/io/ros_messages.hpp"

#include <cstring>

namespace camimu {
namespace {

// Reads primitives in order from one serialized message (layouts in the header). For CDR the
// position is counted from the byte after the encapsulation header, which is what alignment uses.
class Cursor {
 public:
  Cursor(const uint8_t* data, size_t size, MessageEncoding encoding) : data_(data), size_(size), encoding_(encoding) {
    if (encoding_ == MessageEncoding::cdr) {
      if (size_ < 4) throw MessageDecodeError("message ends inside the CDR encapsulation header");
      if (data_[0] != 0 || data_[1] > 1)
        throw MessageDecodeError("CDR encapsulation " + std::to_string(data_[0]) + "," + std::to_string(data_[1]) +
                                 " is not plain CDR (expected 0,0 or 0,1)");
      big_endian_ = data_[1] == 0;
      data_ += 4;
      size_ -= 4;
    }
  }

  uint32_t u32(const char* field) {
    uint32_t v;
    read(&v, sizeof v, field);
    return v;
  }
  int32_t i32(const char* field) {
    int32_t v;
    read(&v, sizeof v, field);
    return v;
  }
  double f64(const char* field) {
    double v;
    read(&v, sizeof v, field);
    return v;
  }
  void skip_f64(size_t n, const char* field) {
    for (size_t i = 0; i < n; ++i) f64(field);
  }
  std::string str(const char* field) {
    const uint32_t n = u32(field);
    if (n > size_ - pos_) throw MessageDecodeError(std::string("message ends inside field '") + field + "'");
    size_t len = n;
    // CDR counts the terminating NUL; ROS 1 has none.
    if (encoding_ == MessageEncoding::cdr && len > 0 && data_[pos_ + len - 1] == '\0') --len;
    std::string s(reinterpret_cast<const char*>(data_ + pos_), len);
    pos_ += n;
    return s;
  }
  MessageEncoding encoding() const { return encoding_; }
  size_t remaining() const { return size_ - pos_; }

 private:
  void read(void* out, size_t n, const char* field) {
    if (encoding_ == MessageEncoding::cdr) pos_ = (pos_ + n - 1) / n * n;
    if (pos_ > size_ || n > size_ - pos_)
      throw MessageDecodeError(std::string("message ends inside field '") + field + "'");
    uint8_t b[8];
    std::memcpy(b, data_ + pos_, n);
    if (big_endian_)
      for (size_t i = 0; i < n / 2; ++i) std::swap(b[i], b[n - 1 - i]);
    std::memcpy(out, b, n);
    pos_ += n;
  }

  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
  MessageEncoding encoding_;
  bool big_endian_ = false;
};

RosHeader header(Cursor& c) {
  RosHeader h;
  if (c.encoding() == MessageEncoding::ros1) {
    c.u32("header.seq");
    const uint32_t sec = c.u32("header.stamp.sec");
    const uint32_t nsec = c.u32("header.stamp.nsec");
    h.stamp_ns = static_cast<int64_t>(sec) * 1000000000 + nsec;
  } else {
    const int32_t sec = c.i32("header.stamp.sec");
    const uint32_t nanosec = c.u32("header.stamp.nanosec");
    h.stamp_ns = static_cast<int64_t>(sec) * 1000000000 + nanosec;
  }
  h.frame_id = c.str("header.frame_id");
  return h;
}

Eigen::Vector3d vector3(Cursor& c, const char* x, const char* y, const char* z) {
  const double vx = c.f64(x), vy = c.f64(y), vz = c.f64(z);
  return {vx, vy, vz};
}

// Pose {Point position, Quaternion orientation} into p.
void pose(Cursor& c, RosPose& p) {
  p.position = vector3(c, "pose.position.x", "pose.position.y", "pose.position.z");
  p.qx = c.f64("pose.orientation.x");
  p.qy = c.f64("pose.orientation.y");
  p.qz = c.f64("pose.orientation.z");
  p.qw = c.f64("pose.orientation.w");
}

// TransformStamped's body after its Header: child_frame_id and Transform.
void transform(Cursor& c, RosPose& p) {
  p.child_frame_id = c.str("child_frame_id");
  p.position = vector3(c, "transform.translation.x", "transform.translation.y", "transform.translation.z");
  p.qx = c.f64("transform.rotation.x");
  p.qy = c.f64("transform.rotation.y");
  p.qz = c.f64("transform.rotation.z");
  p.qw = c.f64("transform.rotation.w");
}

}  // namespace

std::string ros_type_name(const std::string& stored_type) {
  const size_t k = stored_type.find("/msg/");
  if (k == std::string::npos) return stored_type;
  return stored_type.substr(0, k) + "/" + stored_type.substr(k + 5);
}

const std::vector<std::string>& ros_pose_types() {
  static const std::vector<std::string> types = {"geometry_msgs/PoseStamped", "geometry_msgs/PoseWithCovarianceStamped",
                                                 "geometry_msgs/TransformStamped", "nav_msgs/Odometry",
                                                 "tf2_msgs/TFMessage"};
  return types;
}

RosImu decode_ros_imu(const uint8_t* data, size_t size, MessageEncoding encoding) {
  Cursor c(data, size, encoding);
  RosImu m;
  m.header = header(c);
  c.skip_f64(4, "orientation");
  c.skip_f64(9, "orientation_covariance");
  m.angular_velocity = vector3(c, "angular_velocity.x", "angular_velocity.y", "angular_velocity.z");
  c.skip_f64(9, "angular_velocity_covariance");
  m.linear_acceleration = vector3(c, "linear_acceleration.x", "linear_acceleration.y", "linear_acceleration.z");
  c.skip_f64(9, "linear_acceleration_covariance");
  return m;
}

std::vector<RosPose> decode_ros_poses(const std::string& type, const uint8_t* data, size_t size,
                                      MessageEncoding encoding) {
  Cursor c(data, size, encoding);
  std::vector<RosPose> out(1);
  RosPose& p = out[0];
  if (type == "geometry_msgs/PoseStamped") {
    p.header = header(c);
    pose(c, p);
  } else if (type == "geometry_msgs/PoseWithCovarianceStamped") {
    p.header = header(c);
    pose(c, p);
    c.skip_f64(36, "pose.covariance");
  } else if (type == "geometry_msgs/TransformStamped") {
    p.header = header(c);
    transform(c, p);
  } else if (type == "nav_msgs/Odometry") {
    p.header = header(c);
    p.child_frame_id = c.str("child_frame_id");
    pose(c, p);
    c.skip_f64(36, "pose.covariance");
    c.skip_f64(6 + 36, "twist");
  } else if (type == "tf2_msgs/TFMessage") {
    const uint32_t n = c.u32("transforms.length");
    // Each TransformStamped takes at least 7 doubles: a count beyond the bytes is corrupt.
    if (n > c.remaining() / 56)
      throw MessageDecodeError("transforms.length " + std::to_string(n) + " exceeds the message");
    out.resize(n);
    for (RosPose& t : out) {
      t.header = header(c);
      transform(c, t);
    }
  } else {
    throw MessageDecodeError("type " + type + " is not a pose message");
  }
  return out;
}

}  // namespace camimu
