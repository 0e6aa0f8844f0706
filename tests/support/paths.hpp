// Where tests find the project, the shared EuRoC data and the built camimu binary.
#pragma once
#include <optional>
#include <string>

namespace camimu::test {
std::string source_dir();     // project root
std::string data_dir();       // <root>/data
std::string camimu_binary();  // built executable
// ../shared/data/euroc next to the project root, or CAMIMU_SHARED_DATA; empty if absent.
std::string shared_euroc_dir();
// The ROS recordings of the bundled sample that tests/ros/make_recordings.sh writes (ctest's
// RosRecordings.Make, into BUILD/ros_recordings): CAMIMU_ROS_RECORDINGS, else a ros_recordings
// folder in a parent of the built camimu binary; empty if absent.
std::string generated_ros_recordings_dir();
// A fresh empty temp directory, removed when the test process exits unless a test failed
// (or CAMIMU_KEEP_TEST_DIRS is set).
std::string make_temp_dir(const std::string& tag);
// A recording in tests/data/ros/recordings/.
std::string recording_fixture(const std::string& name);
}  // namespace camimu::test
