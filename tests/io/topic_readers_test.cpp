// IMU and pose series from the committed recordings (tests/data/ros/recordings/README.md: written
// by rosbags and mcap, with the values listed there): every container, every pose type, both
// stamp sources, and the errors a user meets (missing topic, wrong type, /tf without frames,
// truncated files).
#include "camimu/io/topic_readers.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "camimu/core/errors.hpp"
#include "camimu/io/recording.hpp"
#include "support/paths.hpp"

namespace camimu {
namespace {
using test::source_dir;


const char* kRecordings[] = {"small.bag", "small_bz2.bag", "small_lz4.bag", "small_lz4.mcap", "small.db3"};

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(TopicReaders, ImuFromEveryContainer) {
  for (const char* name : kRecordings) {
    ImuFormat format;
    format.topic.name = "/imu0";
    const ImuSeries s = read_imu_topic(test::recording_fixture(name), format);
    ASSERT_EQ(s.samples.size(), 3u) << name;
    EXPECT_EQ(s.samples[0].t_ns, 1700000000100000000LL) << name;
    EXPECT_EQ(s.samples[2].t_ns, 1700000000110000000LL) << name;
    EXPECT_EQ(s.samples[1].gyro_radps, Eigen::Vector3d(1.5, -1.25, 1.125)) << name;
    EXPECT_EQ(s.samples[2].accel_mps2, Eigen::Vector3d(9.25, 1.5, -0.75)) << name;
    EXPECT_EQ(s.source.topic, "/imu0");
    EXPECT_EQ(s.source.type, "sensor_msgs/Imu") << name;
    EXPECT_EQ(s.source.frame_id, "imu0") << name;
    EXPECT_EQ(s.source.messages, 3u) << name;
    ASSERT_EQ(s.streams.size(), 1u);
    EXPECT_EQ(s.streams[0].count, 3u);
    // Receive stamps: the recorder's time, 3 ms after the header's in these files.
    format.topic.stamp = StampSource::receive;
    EXPECT_EQ(read_imu_topic(test::recording_fixture(name), format).samples[0].t_ns, 1700000000103000000LL) << name;
  }
}

TEST(TopicReaders, EveryPoseTypeFromEveryContainer) {
  for (const char* name : kRecordings) {
    for (const char* topic : {"/cam0/pose", "/cam0/pose_cov", "/cam0/transform", "/cam0/odom", "/tf"}) {
      TrajectoryFormat format;
      format.topic.name = topic;
      if (std::string(topic) == "/tf") format.topic.parent_frame = "world", format.topic.child_frame = "cam0";
      const Trajectory t = read_trajectory_topic(test::recording_fixture(name), format);
      ASSERT_EQ(t.poses.size(), 3u) << name << " " << topic;
      EXPECT_EQ(t.poses[0].t_ns, 1700000000102000000LL) << name << " " << topic;
      EXPECT_EQ(t.poses[1].p_world_cam, Eigen::Vector3d(1.25, 2.25, 3.25)) << name << " " << topic;
      EXPECT_EQ(t.poses[1].q_world_cam.coeffs(), Eigen::Vector4d(0.0, 0.0, 0.6, 0.8)) << name << " " << topic;
      EXPECT_EQ(t.poses[2].q_world_cam.coeffs(), Eigen::Vector4d(0.6, 0.0, 0.0, 0.8)) << name << " " << topic;
      EXPECT_EQ(t.source.frame_id, "world") << name << " " << topic;
      format.topic.stamp = StampSource::receive;
      EXPECT_EQ(read_trajectory_topic(test::recording_fixture(name), format).poses[0].t_ns, 1700000000109000000LL) << name;
    }
  }
}

TEST(TopicReaders, TfPicksTheNamedTransformAndConventionsApply) {
  TrajectoryFormat format;
  format.topic.name = "/tf";
  format.topic.parent_frame = "world";
  format.topic.child_frame = "base";
  const Trajectory base = read_trajectory_topic(test::recording_fixture("small_lz4.mcap"), format);
  ASSERT_EQ(base.poses.size(), 3u);
  EXPECT_EQ(base.poses[0].p_world_cam, Eigen::Vector3d(0.125, -0.25, 0.5));
  EXPECT_EQ(base.source.child_frame_id, "base");
  // The transform read as T_cam_world: R and p inverted, as for text files.
  format.topic.child_frame = "cam0";
  format.rotation = PoseRotation::R_cam_world;
  format.position = PosePosition::p_cam_world;
  const Trajectory inv = read_trajectory_topic(test::recording_fixture("small.bag"), format);
  const Eigen::Quaterniond q(0.8, 0.0, 0.0, 0.6);  // second pose's q_xyzw = (0, 0, 0.6, 0.8)
  EXPECT_TRUE(inv.poses[1].q_world_cam.isApprox(q.conjugate(), 1e-15));
  EXPECT_TRUE(inv.poses[1].p_world_cam.isApprox(-(q.conjugate() * Eigen::Vector3d(1.25, 2.25, 3.25)), 1e-15));
}

TEST(TopicReaders, ErrorsNameWhatIsThere) {
  ImuFormat imu;
  imu.topic.name = "/imu1";
  const std::string missing = error_of([&] { read_imu_topic(test::recording_fixture("small_lz4.mcap"), imu); });
  EXPECT_NE(missing.find("no messages on topic '/imu1'"), std::string::npos) << missing;
  EXPECT_NE(missing.find("/imu0  (sensor_msgs/msg/Imu, 3 messages)"), std::string::npos) << missing;

  imu.topic.name = "/cam0/pose";
  const std::string wrong = error_of([&] { read_imu_topic(test::recording_fixture("small.bag"), imu); });
  EXPECT_NE(wrong.find("holds geometry_msgs/PoseStamped messages; an IMU topic must be sensor_msgs/Imu"),
            std::string::npos)
      << wrong;

  TrajectoryFormat traj;
  traj.topic.name = "/imu0";
  EXPECT_NE(
      error_of([&] { read_trajectory_topic(test::recording_fixture("small.db3"), traj); }).find("a trajectory topic must be one of"),
      std::string::npos);
  traj.topic.name = "/tf";
  // Without frames the error lists the pairs the topic carries, as docs/recordings.md says (issue 29).
  const std::string no_frames = error_of([&] { read_trajectory_topic(test::recording_fixture("small.db3"), traj); });
  EXPECT_NE(no_frames.find("--tf-frames"), std::string::npos) << no_frames;
  EXPECT_NE(no_frames.find("its frame pairs are:"), std::string::npos) << no_frames;
  EXPECT_NE(no_frames.find("world -> cam0  (3)"), std::string::npos) << no_frames;
  EXPECT_NE(no_frames.find("world -> base  (3)"), std::string::npos) << no_frames;
  traj.topic.parent_frame = "map";
  traj.topic.child_frame = "cam0";
  const std::string frames = error_of([&] { read_trajectory_topic(test::recording_fixture("small.bag"), traj); });
  EXPECT_NE(frames.find("world -> cam0  (3)"), std::string::npos) << frames;
  EXPECT_NE(frames.find("base -> other_frame"), std::string::npos) << frames;

  imu.topic.name = "/imu0";
  for (const char* name : {"truncated.bag", "truncated.mcap"}) {
    const std::string cut = error_of([&] { read_imu_topic(test::recording_fixture(name), imu); });
    EXPECT_NE(cut.find(name), std::string::npos) << cut;
    EXPECT_NE(cut.find("offset"), std::string::npos) << cut;
  }
  // Not a recording at all.
  const std::string csv = error_of([&] { read_imu_topic(source_dir() + "/data/imu0.csv", imu); });
  EXPECT_NE(csv.find("is not a recording"), std::string::npos) << csv;
}

// Cut or corrupted recordings, read through the containers and the decoders: each gives series or
// an InputError, never a crash or a read out of bounds (run under ASan/UBSan by `make asan`).
TEST(TopicReaders, DamagedRecordingsAreInputErrorsNeverCrashes) {
  const std::string dir = test::make_temp_dir("damaged_recordings");
  for (const char* name : {"small_lz4.mcap", "small.db3", "small.bag"}) {
    std::ifstream in(test::recording_fixture(name), std::ios::binary);
    const std::vector<char> good((std::istreambuf_iterator<char>(in)), {});
    ASSERT_FALSE(good.empty()) << name;
    const std::string path = dir + "/" + name;
    const auto read_all = [&path](const std::vector<char>& bytes) {
      std::ofstream(path, std::ios::binary | std::ios::trunc).write(bytes.data(), std::streamsize(bytes.size()));
      ImuFormat imu;
      imu.topic.name = "/imu0";
      TrajectoryFormat tf;
      tf.topic = {"/tf", StampSource::header, "world", "cam0"};
      for (const auto& read : std::vector<std::function<void()>>{[&] { read_imu_topic(path, imu); },
                                                                 [&] { read_trajectory_topic(path, tf); }}) {
        try {
          read();
        } catch (const InputError&) {}
      }
    };
    for (size_t len = 0; len < good.size(); len += 61)
      read_all(std::vector<char>(good.begin(), good.begin() + std::ptrdiff_t(len)));
    std::mt19937 rng(7);
    for (int k = 0; k < 200; ++k) {
      std::vector<char> bad = good;
      bad[rng() % bad.size()] = static_cast<char>(rng());
      read_all(bad);
    }
  }
}

// The bytes of tests/data/ros/recordings/small_lz4.mcap; the offset of its first Chunk (0x06) and
// the end of its Data End record (0x0F). Records: opcode u8, length u64; a Chunk's body starts
// with two u64 times, then uncompressed_size u64.
struct McapBytes {
  std::vector<char> bytes;
  size_t chunk = 0, data_end = 0;
};
McapBytes small_lz4_mcap() {
  std::ifstream in(test::recording_fixture("small_lz4.mcap"), std::ios::binary);
  McapBytes m;
  m.bytes.assign(std::istreambuf_iterator<char>(in), {});
  for (size_t offset = 8; offset + 9 <= m.bytes.size() && m.data_end == 0;) {
    uint64_t length;
    std::memcpy(&length, &m.bytes[offset + 1], 8);
    if (m.bytes[offset] == 0x06 && m.chunk == 0) m.chunk = offset;
    if (m.bytes[offset] == 0x0F) m.data_end = offset + 9 + length;
    offset += 9 + length;
  }
  return m;
}

// Writes `bytes` and reads /imu0 from them: the error message.
std::string imu_read_error(const std::vector<char>& bytes, const std::string& dir) {
  const std::string path = test::make_temp_dir(dir) + "/huge.mcap";
  std::ofstream(path, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
  ImuFormat imu;
  imu.topic.name = "/imu0";
  return error_of([&] { read_imu_topic(path, imu); });
}

constexpr uint64_t kHugeChunkBytes = uint64_t{1} << 50;

// A damaged chunk header claiming 2^50 uncompressed bytes is refused before the MCAP library
// allocates them (under ASan such an allocation aborts the process).
TEST(TopicReaders, HugeMcapChunkIsRefusedBeforeAllocating) {
  McapBytes m = small_lz4_mcap();
  ASSERT_GT(m.chunk, 0u);
  std::memcpy(&m.bytes[m.chunk + 9 + 16], &kHugeChunkBytes, 8);
  const std::string e = imu_read_error(m.bytes, "huge_chunk");
  EXPECT_NE(e.find("offset " + std::to_string(m.chunk) + ": a chunk claims"), std::string::npos) << e;
}

// The same chunk placed in the summary section, right after Data End, where the footer's
// summary_start now points: the summary is never read for it, and the walk that checks chunk sizes
// goes on past Data End to the Footer, as the reader does. (The fuzzer found this one: the walk
// used to stop at Data End while the library read the summary's chunk.)
TEST(TopicReaders, HugeMcapChunkInTheSummaryIsRefusedBeforeAllocating) {
  McapBytes m = small_lz4_mcap();
  ASSERT_GT(m.chunk, 0u);
  ASSERT_GT(m.data_end, m.chunk);
  uint64_t chunk_length;
  std::memcpy(&chunk_length, &m.bytes[m.chunk + 1], 8);
  std::vector<char> copy(m.bytes.begin() + std::ptrdiff_t(m.chunk),
                         m.bytes.begin() + std::ptrdiff_t(m.chunk + 9 + chunk_length));
  std::memcpy(&copy[9 + 16], &kHugeChunkBytes, 8);
  m.bytes.insert(m.bytes.begin() + std::ptrdiff_t(m.data_end), copy.begin(), copy.end());
  const std::string e = imu_read_error(m.bytes, "huge_summary_chunk");
  EXPECT_NE(e.find("offset " + std::to_string(m.data_end) + ": a chunk claims"), std::string::npos) << e;
}

TEST(TopicReaders, TopicSpecSplitsOnlyAtAnExistingFile) {
  const std::string bag = test::recording_fixture("small.bag");
  EXPECT_EQ(split_topic_spec(bag + ":/imu0"), std::make_pair(bag, std::string("/imu0")));
  EXPECT_EQ(split_topic_spec(bag), std::make_pair(bag, std::string()));
  EXPECT_EQ(split_topic_spec("/no/such.bag:/imu0"), std::make_pair(std::string("/no/such.bag:/imu0"), std::string()));
}

TEST(TopicReaders, RecordingKindFromTheFirstBytes) {
  EXPECT_EQ(recording_kind(test::recording_fixture("small.bag")), RecordingKind::ros1_bag);
  EXPECT_EQ(recording_kind(test::recording_fixture("small_lz4.mcap")), RecordingKind::mcap);
  EXPECT_EQ(recording_kind(test::recording_fixture("small.db3")), RecordingKind::ros2_db3);
  EXPECT_EQ(recording_kind(source_dir() + "/data/imu0.csv"), RecordingKind::none);
}

}  // namespace
}  // namespace camimu
