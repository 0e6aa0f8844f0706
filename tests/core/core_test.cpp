// Tests of core/: SHA-256 against the FIPS 180-4 / NIST example vectors (and a file equal to its
// text, including the block boundaries 55/56/64 bytes and a multi-megabyte file), parallel_chunks'
// partition and error propagation, and the error messages' format.
#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <future>
#include <numeric>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "camimu/core/errors.hpp"
#include "camimu/core/log.hpp"
#include "camimu/core/parallel.hpp"
#include "camimu/core/robust_stats.hpp"
#include "camimu/core/sha256.hpp"
#include "support/paths.hpp"

namespace camimu {
namespace {

TEST(Sha256, NistVectors) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, FileEqualsItsText) {
  const std::string dir = test::make_temp_dir("core_sha");
  for (const size_t n : {size_t{0}, size_t{55}, size_t{56}, size_t{63}, size_t{64}, size_t{65}, size_t{3} << 20}) {
    std::string text(n, '\0');
    for (size_t i = 0; i < n; ++i) text[i] = static_cast<char>('a' + (i * 7) % 26);
    const std::string path = dir + "/f" + std::to_string(n);
    std::ofstream(path, std::ios::binary) << text;
    EXPECT_EQ(sha256_file(path), sha256_hex(text)) << n;
  }
}

TEST(Parallel, ChunksCoverEveryItemOnceForAnyThreadCount) {
  for (const int threads : {1, 2, 3, 7}) {
    for (const size_t n : {size_t{0}, size_t{1}, size_t{5}, size_t{1000}}) {
      std::vector<std::atomic<int>> hits(n);
      parallel_chunks(n, threads, [&](size_t, size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) ++hits[i];
      });
      for (size_t i = 0; i < n; ++i) EXPECT_EQ(hits[i].load(), 1) << threads << " threads, item " << i << " of " << n;
    }
  }
  EXPECT_EQ(useful_threads(8, 100, 2048), 1);
  EXPECT_EQ(useful_threads(2, 100000, 2048), 2);
  EXPECT_EQ(useful_threads(0, 100000, 2048), 1);
}

TEST(Parallel, FirstChunksExceptionIsRethrownAfterAllJoin) {
  std::atomic<int> finished{0};
  try {
    parallel_chunks(100, 4, [&](size_t c, size_t, size_t) {
      if (c == 1) throw std::runtime_error("chunk 1");
      if (c == 3) throw std::logic_error("chunk 3");
      ++finished;
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "chunk 1");  // the first chunk's error, in chunk order
  }
  EXPECT_EQ(finished.load(), 2);  // chunks 0 and 2 ran to the end
}

// With a worker pool installed, the same contract: every item once for any chunk count (more
// chunks than workers too), the first chunk's exception after all have run.
TEST(Parallel, PoolRunsEveryChunkOnceAndRethrows) {
  for (const int workers : {1, 3}) {
    WorkerPool pool(workers);
    const WorkerPool::Use use(&pool);
    for (const int threads : {2, 3, 7}) {
      std::vector<std::atomic<int>> hits(1000);
      parallel_chunks(hits.size(), threads, [&](size_t, size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) ++hits[i];
      });
      for (size_t i = 0; i < hits.size(); ++i) ASSERT_EQ(hits[i].load(), 1) << workers << " workers, " << threads;
    }
    std::atomic<int> finished{0};
    EXPECT_THROW(parallel_chunks(100, 4,
                                 [&](size_t c, size_t, size_t) {
                                   if (c == 1) throw std::runtime_error("chunk 1");
                                   ++finished;
                                 }),
                 std::runtime_error);
    EXPECT_EQ(finished.load(), 3);
  }
}

// A chunk that runs parallel_chunks itself, and two threads that share the pool's one worker at
// once (the length check beside finalise), finish: the callers take the chunks no worker took.
TEST(Parallel, PoolNestedAndConcurrentCallsFinish) {
  WorkerPool pool(1);
  const WorkerPool::Use use(&pool);
  std::atomic<long> sum{0};
  auto nested = [&] {
    parallel_chunks(8, 2, [&](size_t, size_t begin, size_t end) {
      parallel_chunks(end - begin, 2, [&](size_t, size_t b, size_t e) { sum += static_cast<long>(e - b); });
    });
  };
  auto beside = std::async(std::launch::async, carry([&] {
                             EXPECT_EQ(WorkerPool::current(), &pool);  // carried to the new thread
                             for (int k = 0; k < 50; ++k) nested();
                           }));
  for (int k = 0; k < 50; ++k) nested();
  beside.get();
  EXPECT_EQ(sum.load(), 100 * 8);
  EXPECT_EQ(WorkerPool::current(), &pool);
}

// The log level is the thread's: a quiet scope on one thread leaves another thread's warnings on
// stderr, and the chunks parallel_chunks runs for the quiet thread stay quiet. (The threads run
// one after the other, joined before the next: no timing.)
TEST(Log, LevelIsPerThreadAndWorkHandedOnKeepsIt) {
  const log::Scoped warn(log::Level::warn);
  testing::internal::CaptureStderr();
  {
    const log::Scoped quiet(log::Level::quiet);
    std::thread other([] { log::warn("other thread"); });
    other.join();
    parallel_chunks(4, 4, [](size_t c, size_t, size_t) { log::warn("chunk " + std::to_string(c)); });
    log::warn("quiet thread");
  }
  parallel_chunks(2, 2, [](size_t c, size_t, size_t) { log::warn("loud chunk " + std::to_string(c)); });
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("camimu: warning: other thread"), std::string::npos) << err;
  EXPECT_EQ(err.find("warning: chunk "), std::string::npos) << err;
  EXPECT_EQ(err.find("quiet thread"), std::string::npos) << err;
  EXPECT_NE(err.find("loud chunk 0"), std::string::npos) << err;
  EXPECT_NE(err.find("loud chunk 1"), std::string::npos) << err;
  EXPECT_EQ(log::level(), log::Level::warn);
}

TEST(Errors, InputErrorFormat) {
  EXPECT_STREQ(InputError("imu.csv", 12, "w_x", "not a number: 'abc'").what(),
               "imu.csv:12: field 'w_x': not a number: 'abc'");
  EXPECT_STREQ(InputError("imu.csv", 0, "", "cannot open file").what(), "imu.csv: cannot open file");
  EXPECT_STREQ(InputError("cfg.yaml", 3, "", "invalid YAML").what(), "cfg.yaml:3: invalid YAML");
  const InputError e("a.tum", 4, "qw", "m");
  EXPECT_EQ(e.path(), "a.tum");
  EXPECT_EQ(e.line(), 4u);
  EXPECT_EQ(e.field(), "qw");
  EXPECT_EQ(e.message(), "m");
  try {
    CAMIMU_CHECK(1 + 1 == 3, "arithmetic");
    FAIL() << "no exception";
  } catch (const InternalError& err) {
    EXPECT_NE(std::string(err.what()).find("check failed: 1 + 1 == 3: arithmetic"), std::string::npos) << err.what();
  }
}

TEST(RobustStats, MedianAndAxisVariance) {
  EXPECT_EQ(median({}), 0.0);
  EXPECT_EQ(median({3, 1, 2}), 2.0);
  EXPECT_EQ(median({4, 1, 3, 2}), 3.0);  // the upper median for an even count
  // MAD about zero of +-1 per axis is 1: variance 1.4826^2.
  const std::vector<Eigen::Vector3d> v = {{1, -1, 1}, {-1, 1, -1}, {1, 1, -1}};
  EXPECT_NEAR(robust_axis_variance(v), 1.4826 * 1.4826, 1e-12);
}

}  // namespace
}  // namespace camimu
