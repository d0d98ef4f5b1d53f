#include "floorcast/core/atomic_file.hpp"

#include <gtest/gtest.h>

#include "floorcast/core/error.hpp"
#include "floorcast/core/file_io.hpp"
#include "floorcast/testing/testing.hpp"

namespace floorcast::core {
namespace {

TEST(AtomicFile, CommitReplacesTarget) {
  testing::TempDir dir;
  const auto target = dir / "out.txt";
  testing::write_text(target, "old");
  write_file_atomically(target, "new contents");
  EXPECT_EQ(read_file(target), "new contents");
  EXPECT_EQ(testing::count_files(dir.path()), 1);
}

TEST(AtomicFile, FailureLeavesTargetAndNoTemporary) {
  testing::TempDir dir;
  const auto target = dir / "out.txt";
  testing::write_text(target, "old");
  EXPECT_THROW(write_atomically(target,
                                [](const std::filesystem::path& tmp) {
                                  testing::write_text(tmp, "half");
                                  fail("interrupted");
                                }),
               Error);
  EXPECT_EQ(read_file(target), "old");
  EXPECT_EQ(testing::count_files(dir.path()), 1);
}

TEST(AtomicFile, MissingDirectoryIsAClearError) {
  testing::TempDir dir;
  try {
    write_file_atomically(dir / "no/such/dir/out.txt", "x");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
}

TEST(ReadFile, RefusesOversizedFileBeforeAllocating) {
  testing::TempDir dir;
  testing::write_text(dir / "big", std::string(1000, 'x'));
  EXPECT_THROW(read_file(dir / "big", 999), Error);
  EXPECT_EQ(read_file(dir / "big", 1000).size(), 1000u);
  EXPECT_THROW(read_file(dir / "missing"), Error);
}

}  // namespace
}  // namespace floorcast::core

namespace floorcast::core {
namespace {

TEST(RefuseOutputOverInput, CatchesTheSameFileUnderAnotherName) {
  testing::TempDir dir;
  write_file_atomically(dir / "in.h5", "x");
  std::filesystem::create_hard_link(dir / "in.h5", dir / "link.h5");
  EXPECT_THROW(refuse_output_over_input(dir / "in.h5", "--out", {dir / "other", dir / "in.h5"}),
               Error);
  EXPECT_THROW(refuse_output_over_input(dir / "link.h5", "--out", {dir / "in.h5"}), Error);
  EXPECT_THROW(refuse_output_over_input(dir / "." / "in.h5", "--out", {dir / "in.h5"}), Error);
  EXPECT_NO_THROW(refuse_output_over_input(dir / "new.h5", "--out", {dir / "in.h5"}));
  write_file_atomically(dir / "other.h5", "x");
  EXPECT_NO_THROW(refuse_output_over_input(dir / "other.h5", "--out", {dir / "in.h5"}));
}

}  // namespace
}  // namespace floorcast::core
