// quadcheck cli: progress on stderr for long jobs.
//
// Silent unless stderr is a terminal, and silent for the first two seconds,
// so short runs and logs stay clean. Updates at most a few times a second on
// one line (carriage return), and clears it when done.
#pragma once

#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>

namespace quadcheck::cli {

class Progress {
 public:
  using Clock = std::chrono::steady_clock;

  // `what` names the job ("eval"), `unit` the things counted ("vectors").
  Progress(const char* what, const char* unit)
      : what_(what), unit_(unit), enabled_(::isatty(STDERR_FILENO) == 1), start_(Clock::now()),
        next_(start_ + std::chrono::seconds(2)) {}
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  ~Progress() { finish(); }

  // Reports `done` things so far and, when known, the fraction of the work
  // done in [0, 1] (e.g. bytes read / file size); a negative fraction means
  // unknown.
  void update(std::uint64_t done, double fraction = -1.0) {
    if (!enabled_) return;
    if ((++calls_ & 0xFFu) != 0 && !shown_) return;  // cheap until the first report is due
    const auto now = Clock::now();
    if (now < next_) return;
    next_ = now + std::chrono::milliseconds(250);
    const double secs = std::chrono::duration<double>(now - start_).count();
    const double rate = secs > 0 ? static_cast<double>(done) / secs : 0.0;
    if (fraction >= 0.0)
      std::fprintf(stderr, "\r%s: %llu %s (%.0f%%), %.0f/s   ", what_, static_cast<unsigned long long>(done),
                   unit_, 100.0 * fraction, rate);
    else
      std::fprintf(stderr, "\r%s: %llu %s, %.0f/s   ", what_, static_cast<unsigned long long>(done), unit_,
                   rate);
    std::fflush(stderr);
    shown_ = true;
  }

  // Clears the progress line (if one was shown).
  void finish() {
    if (!shown_) return;
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
    shown_ = false;
  }

 private:
  const char* what_;
  const char* unit_;
  bool enabled_;
  bool shown_ = false;
  std::uint64_t calls_ = 0;
  Clock::time_point start_;
  Clock::time_point next_;
};

}  // namespace quadcheck::cli
