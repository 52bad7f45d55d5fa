// Progress of a long command on stderr. Nothing at all for the first
// second, so that quick runs stay silent; then, on a terminal, one bar
// redrawn in place with the counts and the time left, and elsewhere (logs,
// pipes) a plain line at every tenth of the work. `quiet` silences it.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdio>
#include <mutex>
#include <string>

namespace faisceau {

class Progress {
 public:
  // `what` says what is done ("raster"), `unit` what is counted ("regions").
  Progress(std::string what, std::string unit, std::size_t total, bool quiet = false,
           std::FILE* to = stderr, std::chrono::milliseconds silent_start = std::chrono::milliseconds(1000));
  ~Progress();  // finish()
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void advance(std::size_t units = 1);  // from any thread
  // The last line (only if something was shown); later calls do nothing.
  void finish();

 private:
  using Clock = std::chrono::steady_clock;
  void show(bool last);

  std::string what_, unit_;
  std::size_t total_, done_ = 0;
  std::FILE* to_;
  bool quiet_, terminal_, shown_ = false, finished_ = false;
  std::chrono::milliseconds silent_start_;
  Clock::time_point start_, last_draw_;
  std::size_t next_tenth_ = 1;  // plain lines: the next tenth of the work to report
  std::mutex mutex_;            // advance() may come from several threads
};

}  // namespace faisceau
