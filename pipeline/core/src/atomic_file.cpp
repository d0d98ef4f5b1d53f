#include "floorcast/core/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <random>

#include "floorcast/core/error.hpp"

namespace floorcast::core {
namespace fs = std::filesystem;

namespace {
std::string random_suffix() {
  static thread_local std::mt19937_64 rng{std::random_device{}()};
  static constexpr char kAlphabet[] = "abcdefghijklmnopqrstuvwxyz0123456789";
  std::string s(8, 'x');
  for (char& c : s) c = kAlphabet[rng() % (sizeof(kAlphabet) - 1)];
  return s;
}

void fsync_path(const fs::path& p) {
  const int fd = ::open(p.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return;  // best effort: the rename is what makes the write atomic
  ::fsync(fd);
  ::close(fd);
}
}  // namespace

AtomicFile::AtomicFile(fs::path target) : target_(std::move(target)) {
  const fs::path dir = target_.has_parent_path() ? target_.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    fail(target_.string(), ": cannot write: directory ", dir.string(), " does not exist");
  if (::access(dir.c_str(), W_OK) != 0)
    fail(target_.string(), ": cannot write: directory ", dir.string(), " is not writable (",
         std::strerror(errno), ")");
  if (fs::is_directory(target_, ec)) fail(target_.string(), ": cannot write: it is a directory");
  temp_ = target_;
  temp_ += ".tmp." + random_suffix();
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    std::error_code ec;
    fs::remove(temp_, ec);
  }
}

void AtomicFile::commit() {
  if (!fs::exists(temp_)) fail(target_.string(), ": nothing was written to ", temp_.string());
  fsync_path(temp_);
  std::error_code ec;
  fs::rename(temp_, target_, ec);
  if (ec) fail(target_.string(), ": cannot rename ", temp_.string(), " over it: ", ec.message());
  committed_ = true;
}

void write_atomically(const fs::path& target, const std::function<void(const fs::path&)>& write) {
  AtomicFile file(target);
  write(file.temp_path());
  file.commit();
}

void write_file_atomically(const fs::path& target, std::string_view bytes) {
  write_atomically(target, [&](const fs::path& tmp) {
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) fail(target.string(), ": cannot create ", tmp.string(), ": ", std::strerror(errno));
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
      if (n < 0) {
        if (errno == EINTR) continue;
        const int err = errno;
        ::close(fd);
        fail(target.string(), ": write failed: ", std::strerror(err));
      }
      done += std::size_t(n);
    }
    if (::close(fd) != 0) fail(target.string(), ": close failed: ", std::strerror(errno));
  });
}

}  // namespace floorcast::core
