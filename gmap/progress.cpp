#include "gmap/progress.h"

#include <algorithm>

#include <unistd.h>

namespace faisceau {
namespace {

constexpr std::chrono::milliseconds kRedraw{100};        // terminal bar: at most 10 redraws a second
constexpr int kBarWidth = 30;

double seconds(std::chrono::steady_clock::duration d) { return std::chrono::duration<double>(d).count(); }

}  // namespace

Progress::Progress(std::string what, std::string unit, std::size_t total, bool quiet, std::FILE* to,
                   std::chrono::milliseconds silent_start)
    : what_(std::move(what)),
      unit_(std::move(unit)),
      total_(total),
      to_(to),
      quiet_(quiet),
      terminal_(isatty(fileno(to)) != 0),
      silent_start_(silent_start),
      start_(Clock::now()),
      last_draw_(start_) {}

Progress::~Progress() { finish(); }

void Progress::advance(std::size_t units) {
  const std::lock_guard<std::mutex> lock(mutex_);
  done_ = std::min(total_, done_ + units);
  if (quiet_ || finished_) return;
  const Clock::time_point now = Clock::now();
  if (now - start_ < silent_start_) return;
  if (terminal_) {
    if (!shown_ || now - last_draw_ >= kRedraw) show(false);
  } else if (done_ < total_ && (!shown_ || done_ * 10 >= next_tenth_ * total_)) {  // the end is finish()'s line
    show(false);
  }
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  if (shown_) show(true);
}

void Progress::show(bool last) {
  const Clock::time_point now = Clock::now();
  const double elapsed = seconds(now - start_);
  const double fraction = total_ > 0 ? double(done_) / double(total_) : 1.0;
  char tail[96];
  if (last) std::snprintf(tail, sizeof tail, "done in %.1f s", elapsed);
  else if (fraction > 0) std::snprintf(tail, sizeof tail, "%.1f s, about %.0f s left", elapsed,
                                       elapsed * (1 - fraction) / fraction);
  else std::snprintf(tail, sizeof tail, "%.1f s", elapsed);
  if (terminal_) {
    const int filled = int(fraction * kBarWidth);
    const std::string bar = std::string(std::size_t(filled), '#') + std::string(std::size_t(kBarWidth - filled), '.');
    std::fprintf(to_, "\rfaisceau: %s [%s] %zu/%zu %s, %s\x1b[K%s", what_.c_str(), bar.c_str(), done_, total_, unit_.c_str(),
                 tail, last ? "\n" : "");
  } else {
    std::fprintf(to_, "faisceau: %s: %3d%% (%zu/%zu %s), %s\n", what_.c_str(), int(100 * fraction), done_, total_,
                 unit_.c_str(), tail);
    // The next tenth at least half a tenth away (the first line comes at
    // any point of the work).
    next_tenth_ = std::size_t(fraction * 10 + 0.5) + 1;
  }
  std::fflush(to_);
  shown_ = true;
  last_draw_ = now;
}

}  // namespace faisceau
