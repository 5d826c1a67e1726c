// Progress of long work on a terminal ("label  12/20  60%  3.1 s"), silent in pipes.
#pragma once
#include <chrono>
#include <mutex>
#include <string>

namespace bodyspace {

class Progress {
 public:
  /// Shows progress on stderr when `enabled` and stderr is a terminal.
  Progress(std::string label, long total, bool enabled);
  ~Progress();
  /// One more unit done; safe from several threads.
  void tick();
  /// Clears the line (also done by the destructor).
  void finish();

 private:
  std::string label_;
  long total_;
  long done_ = 0;
  bool active_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_;
  std::mutex mutex_;
};

}  // namespace bodyspace
