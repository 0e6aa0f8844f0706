// The ROS 1 bag and ROS 2 db3 container readers (io/bag_file.cpp, io/db3_file.cpp) on fixtures
// written by independent writers (tests/ros/make_recordings.py; values in
// tests/data/ros/recordings/README.md) and on damaged files.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <sys/stat.h>
#include <vector>

#include "camimu/core/errors.hpp"
#include "camimu/io/recording.hpp"
#include "support/paths.hpp"

namespace camimu {
namespace {


#define REQUIRE_GENERATED(dir)                                                                        \
  const std::string dir = test::generated_ros_recordings_dir();                                       \
  if (dir.empty()) {                                                                                  \
    const char* ci = std::getenv("CI");                                                               \
    if (ci && std::string(ci) == "true") FAIL() << "CI=true but no generated ROS recordings found";   \
    GTEST_SKIP() << "no generated recordings: run tests/ros/make_recordings.sh BUILD/ros_recordings"; \
  }

std::vector<uint8_t> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), {});
}

void write_bytes(const std::string& path, const std::vector<uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

uint32_t u32_at(const std::vector<uint8_t>& b, size_t off) {
  uint32_t v;
  std::memcpy(&v, b.data() + off, 4);
  return v;
}
double f64_at(const std::vector<uint8_t>& b, size_t off) {
  double v;
  std::memcpy(&v, b.data() + off, 8);
  return v;
}

struct Msg {
  int64_t t;
  std::vector<uint8_t> bytes;
  bool operator==(const Msg& o) const { return t == o.t && bytes == o.bytes; }
};

using Reader = bool (*)(const std::string&, const std::string&, const MessageVisitor&, RecordingTopic&);

std::vector<Msg> messages(Reader read, const std::string& path, const std::string& topic) {
  std::vector<Msg> out;
  RecordingTopic d;
  const bool found = read(
      path, topic,
      [&](const RecordedMessage& m) {
        out.push_back({m.receive_time_ns, std::vector<uint8_t>(m.data, m.data + m.size)});
      },
      d);
  EXPECT_TRUE(found) << path << " " << topic;
  EXPECT_EQ(d.count, out.size());
  if (!out.empty()) {
    EXPECT_EQ(d.first_ns, out.front().t);
    EXPECT_EQ(d.last_ns, out.back().t);
  }
  return out;
}

const std::vector<std::string> kTopics = {"/cam0/odom",      "/cam0/pose", "/cam0/pose_cov",
                                          "/cam0/transform", "/imu0",      "/tf"};
constexpr int64_t kS = 1700000000LL * 1000000000LL;

void expect_small_topics(const std::vector<RecordingTopic>& topics, MessageEncoding enc, bool ros1_types) {
  ASSERT_EQ(topics.size(), kTopics.size());
  const std::vector<std::string> types1 = {"nav_msgs/Odometry",
                                           "geometry_msgs/PoseStamped",
                                           "geometry_msgs/PoseWithCovarianceStamped",
                                           "geometry_msgs/TransformStamped",
                                           "sensor_msgs/Imu",
                                           "tf2_msgs/TFMessage"};
  for (size_t i = 0; i < topics.size(); ++i) {
    SCOPED_TRACE(kTopics[i]);
    EXPECT_EQ(topics[i].name, kTopics[i]);
    std::string type = types1[i];
    if (!ros1_types) type.insert(type.find('/'), "/msg");
    EXPECT_EQ(topics[i].type, type);
    EXPECT_EQ(topics[i].encoding, enc);
    const bool imu = kTopics[i] == "/imu0";
    EXPECT_EQ(topics[i].count, kTopics[i] == "/tf" ? 4u : 3u);
    // Receive time = stamp + 3 ms (IMU) or + 7 ms (poses); README.md's table.
    EXPECT_EQ(topics[i].first_ns, kS + (imu ? 103000000 : 109000000));
    EXPECT_EQ(topics[i].last_ns, kS + (imu ? 113000000 : 209000000));
  }
}

TEST(RecordingContainersBag, TopicsOfTheSmallBag) {
  for (const char* name : {"small.bag", "small_bz2.bag", "small_lz4.bag"}) {
    SCOPED_TRACE(name);
    expect_small_topics(bag_topics(test::recording_fixture(name)), MessageEncoding::ros1, true);
  }
}

TEST(RecordingContainersBag, FirstImuMessageBytesDecodeByHand) {
  const auto msgs = messages(read_bag_messages, test::recording_fixture("small.bag"), "/imu0");
  ASSERT_EQ(msgs.size(), 3u);
  const std::vector<uint8_t>& b = msgs[0].bytes;
  // ROS 1 Imu: u32 seq, u32 sec, u32 nsec, u32 len + "imu0", 4 f64 orientation, 9 f64 covariance,
  // 3 f64 angular velocity, 9 f64, 3 f64 linear acceleration, 9 f64.
  ASSERT_EQ(b.size(), 20u + 32 + 72 + 24 + 72 + 24 + 72);
  EXPECT_EQ(u32_at(b, 0), 0u);
  EXPECT_EQ(u32_at(b, 4), 1700000000u);
  EXPECT_EQ(u32_at(b, 8), 100000000u);
  EXPECT_EQ(u32_at(b, 12), 4u);
  EXPECT_EQ(std::string(b.begin() + 16, b.begin() + 20), "imu0");
  EXPECT_EQ(f64_at(b, 20 + 24), 1.0);  // orientation w
  EXPECT_EQ(f64_at(b, 52), -1.0);      // orientation_covariance[0]: no orientation
  EXPECT_EQ(f64_at(b, 124), 0.5);      // angular_velocity
  EXPECT_EQ(f64_at(b, 132), -0.25);
  EXPECT_EQ(f64_at(b, 140), 0.125);
  EXPECT_EQ(f64_at(b, 220), 9.75);       // linear_acceleration x
  EXPECT_EQ(msgs[0].t, kS + 103000000);  // the record time, not the header stamp
  EXPECT_EQ(msgs[1].t, kS + 108000000);
  EXPECT_EQ(msgs[2].t, kS + 113000000);
  EXPECT_EQ(u32_at(msgs[2].bytes, 0), 2u);  // seq
  EXPECT_EQ(f64_at(msgs[2].bytes, 124), 2.5);
}

TEST(RecordingContainersBag, TfMessagesInReceiveOrderWithFileOrderOnTies) {
  const auto tf = messages(read_bag_messages, test::recording_fixture("small.bag"), "/tf");
  ASSERT_EQ(tf.size(), 4u);
  const std::vector<int64_t> t = {kS + 109000000, kS + 109000000, kS + 159000000, kS + 209000000};
  const std::vector<uint32_t> transforms = {2, 1, 2, 2};  // the base->other_frame one comes second
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(tf[i].t, t[i]);
    EXPECT_EQ(u32_at(tf[i].bytes, 0), transforms[i]);
  }
}

TEST(RecordingContainersBag, CompressedBagsHoldTheSameMessages) {
  for (const std::string& topic : kTopics) {
    SCOPED_TRACE(topic);
    const auto plain = messages(read_bag_messages, test::recording_fixture("small.bag"), topic);
    EXPECT_EQ(messages(read_bag_messages, test::recording_fixture("small_bz2.bag"), topic), plain);
    EXPECT_EQ(messages(read_bag_messages, test::recording_fixture("small_lz4.bag"), topic), plain);
  }
}

TEST(RecordingContainersBag, MissingTopicIsFalse) {
  RecordingTopic d;
  int visits = 0;
  EXPECT_FALSE(read_bag_messages(
      test::recording_fixture("small.bag"), "/imu1", [&](const RecordedMessage&) { ++visits; }, d));
  EXPECT_EQ(visits, 0);
}

void expect_offset_error(const std::function<void()>& f, const std::string& name) {
  try {
    f();
    ADD_FAILURE() << "no InputError for " << name;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(name), std::string::npos) << what;
    EXPECT_NE(what.find("offset"), std::string::npos) << what;
  }
}

TEST(RecordingContainersBag, TruncatedBagIsAnInputErrorWithTheOffset) {
  const std::string path = test::recording_fixture("truncated.bag");
  expect_offset_error([&] { bag_topics(path); }, "truncated.bag");
  RecordingTopic d;
  expect_offset_error(
      [&] {
        read_bag_messages(
            path, "/imu0", [](const RecordedMessage&) {}, d);
      },
      "truncated.bag");
}

TEST(RecordingContainersBag, GarbageAndEmptyFilesAreInputErrors) {
  const std::string dir = test::make_temp_dir("bag_garbage");
  std::mt19937 rng(7);
  std::vector<uint8_t> garbage(5000);
  for (auto& byte : garbage) byte = uint8_t(rng());
  write_bytes(dir + "/garbage.bag", garbage);
  EXPECT_THROW(bag_topics(dir + "/garbage.bag"), InputError);
  const std::string magic = "#ROSBAG V2.0\n";
  std::copy(magic.begin(), magic.end(), garbage.begin());
  write_bytes(dir + "/magic_then_garbage.bag", garbage);
  EXPECT_THROW(bag_topics(dir + "/magic_then_garbage.bag"), InputError);
  write_bytes(dir + "/empty.bag", {});
  EXPECT_THROW(bag_topics(dir + "/empty.bag"), InputError);
  EXPECT_THROW(bag_topics(dir + "/no_such.bag"), InputError);
}

// Every prefix and many single-byte corruptions of the small bags: an InputError or a result,
// never a crash or an overread (meaningful under make asan).
TEST(RecordingContainersBag, DamagedBagsNeverCrash) {
  const std::string dir = test::make_temp_dir("bag_damage");
  for (const char* name : {"small.bag", "small_lz4.bag", "small_bz2.bag"}) {
    const std::vector<uint8_t> good = read_bytes(test::recording_fixture(name));
    ASSERT_FALSE(good.empty());
    const std::string path = dir + "/" + name;
    const size_t step = std::string(name) == "small_bz2.bag" ? 97 : 13;
    for (size_t len = 0; len < good.size(); len += step) {
      write_bytes(path, std::vector<uint8_t>(good.begin(), good.begin() + std::ptrdiff_t(len)));
      try {
        RecordingTopic d;
        read_bag_messages(
            path, "/imu0", [](const RecordedMessage&) {}, d);
      } catch (const InputError&) {}
    }
    std::mt19937 rng(11);
    for (int k = 0; k < 300; ++k) {
      std::vector<uint8_t> bad = good;
      bad[rng() % bad.size()] = uint8_t(rng());
      write_bytes(path, bad);
      try {
        bag_topics(path);
        RecordingTopic d;
        read_bag_messages(
            path, "/tf", [](const RecordedMessage& m) { ASSERT_TRUE(m.size == 0 || m.data); }, d);
      } catch (const InputError&) {}
    }
  }
}

TEST(RecordingContainersBag, GeneratedSampleBagsAgree) {
  REQUIRE_GENERATED(dir);
  const auto topics = bag_topics(dir + "/sample.bag");
  ASSERT_EQ(topics.size(), kTopics.size());
  EXPECT_EQ(topics[4].name, "/imu0");
  EXPECT_EQ(topics[4].count, 10000u);
  EXPECT_EQ(topics[4].first_ns, 1403715288862142976LL + 3000000);  // data/imu0.csv's first stamp + 3 ms
  EXPECT_EQ(topics[1].count, 982u);
  EXPECT_EQ(topics[5].count, 982u + 99u);  // every 10th pose adds a base->other_frame message
  for (const std::string& topic : {std::string("/imu0"), std::string("/tf")}) {
    SCOPED_TRACE(topic);
    const auto plain = messages(read_bag_messages, dir + "/sample.bag", topic);
    for (size_t i = 1; i < plain.size(); ++i) ASSERT_LE(plain[i - 1].t, plain[i].t);
    EXPECT_EQ(messages(read_bag_messages, dir + "/sample_bz2.bag", topic), plain);
    EXPECT_EQ(messages(read_bag_messages, dir + "/sample_lz4.bag", topic), plain);
  }
}

TEST(RecordingContainersDb3, TopicsOfTheSmallDb3) {
  expect_small_topics(db3_topics(test::recording_fixture("small.db3")), MessageEncoding::cdr, false);
}

TEST(RecordingContainersDb3, FirstImuMessageBytesDecodeByHand) {
  const auto msgs = messages(read_db3_messages, test::recording_fixture("small.db3"), "/imu0");
  ASSERT_EQ(msgs.size(), 3u);
  const std::vector<uint8_t>& b = msgs[0].bytes;
  // CDR: 4-byte encapsulation (little endian), i32 sec, u32 nanosec, u32 len 5 + "imu0\0", pad to 8
  // (counted after the encapsulation header), then the f64 fields as in ROS 1.
  ASSERT_EQ(b.size(), 28u + 32 + 72 + 24 + 72 + 24 + 72);
  EXPECT_EQ(b[1], 1);  // CDR_LE
  EXPECT_EQ(u32_at(b, 4), 1700000000u);
  EXPECT_EQ(u32_at(b, 8), 100000000u);
  EXPECT_EQ(u32_at(b, 12), 5u);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(b.data() + 16)), "imu0");
  EXPECT_EQ(f64_at(b, 28 + 24), 1.0);  // orientation w
  EXPECT_EQ(f64_at(b, 60), -1.0);      // orientation_covariance[0]
  EXPECT_EQ(f64_at(b, 132), 0.5);
  EXPECT_EQ(f64_at(b, 140), -0.25);
  EXPECT_EQ(f64_at(b, 148), 0.125);
  EXPECT_EQ(msgs[0].t, kS + 103000000);
  EXPECT_EQ(msgs[2].t, kS + 113000000);
}

TEST(RecordingContainersDb3, TfMessagesInReceiveOrderWithRowOrderOnTies) {
  const auto tf = messages(read_db3_messages, test::recording_fixture("small.db3"), "/tf");
  ASSERT_EQ(tf.size(), 4u);
  const std::vector<uint32_t> transforms = {2, 1, 2, 2};
  for (size_t i = 0; i < 4; ++i) EXPECT_EQ(u32_at(tf[i].bytes, 4), transforms[i]);  // CDR sequence length
  EXPECT_EQ(tf[0].t, tf[1].t);
  EXPECT_LT(tf[1].t, tf[2].t);
}

TEST(RecordingContainersDb3, MissingTopicIsFalse) {
  RecordingTopic d;
  EXPECT_FALSE(read_db3_messages(
      test::recording_fixture("small.db3"), "/imu1", [](const RecordedMessage&) {}, d));
}

TEST(RecordingContainersDb3, NotARosbag2DatabaseIsAClearInputError) {
  const std::string dir = test::make_temp_dir("db3_bad");
  const std::string other = dir + "/other.db3";
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(other.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "CREATE TABLE points(x REAL)", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
  try {
    db3_topics(other);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("other.db3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not a ROS 2 bag"), std::string::npos) << e.what();
  }
  std::mt19937 rng(3);
  std::vector<uint8_t> garbage(4096);
  for (auto& byte : garbage) byte = uint8_t(rng());
  write_bytes(dir + "/garbage.db3", garbage);
  EXPECT_THROW(db3_topics(dir + "/garbage.db3"), InputError);
  write_bytes(dir + "/empty.db3", {});
  EXPECT_THROW(db3_topics(dir + "/empty.db3"), InputError);
  EXPECT_THROW(db3_topics(dir + "/no_such.db3"), InputError);
  // Cut in the middle of its pages: SQLite reports the damage; we pass it on as an InputError.
  const std::vector<uint8_t> good = read_bytes(test::recording_fixture("small.db3"));
  write_bytes(dir + "/cut.db3",
              std::vector<uint8_t>(good.begin(), good.begin() + std::ptrdiff_t(good.size() * 6 / 10)));
  try {
    RecordingTopic d;
    read_db3_messages(
        dir + "/cut.db3", "/imu0", [](const RecordedMessage&) {}, d);
    db3_topics(dir + "/cut.db3");
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cut.db3"), std::string::npos) << e.what();
  }
}

TEST(RecordingContainersDb3, GeneratedSampleDb3MatchesTheSample) {
  REQUIRE_GENERATED(dir);
  const auto topics = db3_topics(dir + "/sample_db3/sample_db3.db3");
  ASSERT_EQ(topics.size(), kTopics.size());
  EXPECT_EQ(topics[4].count, 10000u);
  EXPECT_EQ(topics[4].first_ns, 1403715288862142976LL + 3000000);
  EXPECT_EQ(topics[5].count, 1081u);
  const auto bag = bag_topics(dir + "/sample.bag");
  for (size_t i = 0; i < topics.size(); ++i) {
    EXPECT_EQ(topics[i].count, bag[i].count);
    EXPECT_EQ(topics[i].first_ns, bag[i].first_ns);
    EXPECT_EQ(topics[i].last_ns, bag[i].last_ns);
  }
}

}  // namespace
}  // namespace camimu
