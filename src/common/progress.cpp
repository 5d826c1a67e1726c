#include "common/progress.h"

#include <cstdio>
#include <unistd.h>

namespace bodyspace {

Progress::Progress(std::string label, long total, bool enabled)
    : label_(std::move(label)), total_(total), active_(enabled && isatty(STDERR_FILENO)),
      start_(std::chrono::steady_clock::now()) {}

Progress::~Progress() { finish(); }

void Progress::tick() {
  std::lock_guard<std::mutex> lock(mutex_);
  ++done_;
  if (!active_) return;
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::fprintf(stderr, "\r%s  %ld/%ld  %3.0f%%  %.1f s", label_.c_str(), done_, total_,
               total_ > 0 ? 100.0 * static_cast<double>(done_) / static_cast<double>(total_) : 100.0, secs);
  std::fflush(stderr);
}

void Progress::finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!active_ || finished_) return;
  finished_ = true;
  std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
}

}  // namespace bodyspace
