#include "floorcast/robot/run_csv.hpp"

#include <cerrno>
#include <cstring>

#include "floorcast/core/error.hpp"

namespace floorcast::robot {

CsvFile::CsvFile(const std::filesystem::path& target, const char* header) : atomic_(target) {
  file_ = std::fopen(atomic_.temp_path().c_str(), "wb");
  if (!file_) core::fail(target.string(), ": cannot open for writing (", std::strerror(errno), ")");
  std::fputs(header, file_);
}

CsvFile::~CsvFile() {
  if (file_) std::fclose(file_);
}

void CsvFile::flush_every(double t_s) {
  if (t_s - last_flush_s_ < 1.0) return;
  last_flush_s_ = t_s;
  std::fflush(file_);
}

void CsvFile::commit() {
  if (!file_) return;
  const bool failed = std::ferror(file_) != 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (failed || !closed) core::fail(atomic_.target().string(), ": writing failed");
  atomic_.commit();
}

EstimateCsv::EstimateCsv(const std::filesystem::path& path) : csv_(path, "t,module,x,y,theta\n") {}

void EstimateCsv::row(double t_s, int module, const core::Pose2& pose) {
  std::fprintf(csv_.file(), "%.6f,%d,%.6f,%.6f,%.6f\n", t_s, module, pose.x, pose.y, pose.theta);
  csv_.flush_every(t_s);
}

EventCsv::EventCsv(const std::filesystem::path& path) : csv_(path, "t,kind,detail\n") {}

void EventCsv::event(double t_s, std::string_view kind, std::string_view detail) {
  std::FILE* f = csv_.file();
  std::fprintf(f, "%.6f,%.*s,", t_s, int(kind.size()), kind.data());
  if (detail.find_first_of(",\"\n") == std::string_view::npos) {
    std::fwrite(detail.data(), 1, detail.size(), f);
  } else {
    std::fputc('"', f);
    for (const char c : detail) {
      if (c == '"') std::fputc('"', f);
      std::fputc(c == '\n' ? ' ' : c, f);
    }
    std::fputc('"', f);
  }
  std::fputc('\n', f);
  std::fflush(f);  // events are few; each is on disk at once
}

}  // namespace floorcast::robot
