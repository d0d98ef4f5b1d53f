#include "floorcast/core/atomic_file.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>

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

// The temporaries in dir (names containing ".tmp.").
int temporaries(const std::filesystem::path& dir) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    n += e.path().filename().string().find(".tmp.") != std::string::npos;
  return n;
}

// A child process opens an AtomicFile for dir/out.bin, writes to its temporary, tells the parent
// through a pipe, and waits to be killed. Returns the child's pid.
pid_t child_writing(const std::filesystem::path& target, bool cleanup_on_signals) {
  int fds[2];
  if (::pipe(fds) != 0) return -1;
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    if (cleanup_on_signals) install_temporary_cleanup();
    AtomicFile f(target);
    testing::write_text(f.temp_path(), std::string(1 << 20, 'x'));
    const char ready = 'r';
    if (::write(fds[1], &ready, 1) != 1) std::_Exit(2);
    for (;;) ::pause();
  }
  ::close(fds[1]);
  char c = 0;
  const bool ok = ::read(fds[0], &c, 1) == 1;
  ::close(fds[0]);
  return ok ? pid : -1;
}

TEST(AtomicFile, TemporaryNameCarriesThePid) {
  testing::TempDir dir;
  AtomicFile f(dir / "rays.h5");
  const std::string name = f.temp_path().filename().string();
  EXPECT_EQ(name.rfind("rays.h5.tmp." + std::to_string(::getpid()) + ".", 0), 0u) << name;
}

TEST(AtomicFile, SigintAndSigtermRemoveTheTemporaryAndStillEndTheProcess) {
  for (int sig : {SIGINT, SIGTERM}) {
    testing::TempDir dir;
    const pid_t pid = child_writing(dir / "out.bin", true);
    ASSERT_GT(pid, 0);
    EXPECT_EQ(temporaries(dir.path()), 1);
    ASSERT_EQ(::kill(pid, sig), 0);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << status;  // re-raised
    EXPECT_EQ(testing::count_files(dir.path()), 0);
  }
}

TEST(AtomicFile, TemporariesOfDeadProcessesAreSweptOnTheNextRun) {
  testing::TempDir dir;
  const pid_t pid = child_writing(dir / "out.bin", true);
  ASSERT_GT(pid, 0);
  ASSERT_EQ(::kill(pid, SIGKILL), 0);  // no handler runs
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_EQ(temporaries(dir.path()), 1);
  EXPECT_EQ(stale_temporaries(dir / "out.bin").size(), 1u);
  // A live process's temporary (this one's parent's, say) and other targets' are kept.
  const std::string live = "out.bin.tmp." + std::to_string(::getppid()) + ".abcdefgh";
  testing::write_text(dir / live, "busy");
  testing::write_text(dir / "other.bin.tmp.999999999.abcdefgh", "not ours");
  write_file_atomically(dir / "out.bin", "done");
  EXPECT_EQ(read_file(dir / "out.bin"), "done");
  EXPECT_TRUE(std::filesystem::exists(dir / live));
  EXPECT_TRUE(std::filesystem::exists(dir / "other.bin.tmp.999999999.abcdefgh"));
  EXPECT_EQ(temporaries(dir.path()), 2);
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
