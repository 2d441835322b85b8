#include "wetgran/app/progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace wetgran {

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "--:--";
  const long s = std::lround(seconds);
  if (s >= 3600) return fmt::format("{}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60);
  return fmt::format("{}:{:02}", s / 60, s % 60);
}

std::string progress_text(const std::string& stage, double value, double target, double start, double elapsed,
                          long steps, double particle_steps, const std::string& extra, EndEstimate end) {
  const std::string rates = fmt::format("{:.3g} steps/s  {:.3g} particle-steps/s  {}", elapsed > 0 ? steps / elapsed : 0.0,
                                        elapsed > 0 ? particle_steps / elapsed : 0.0, extra);
  if (end == EndEstimate::unknown)
    return fmt::format("{} {:.3f}  {}  elapsed {}", stage, value, rates, format_duration(elapsed));
  const double done = value - start;
  const double left = done > 0 ? elapsed * (target - value) / done : NAN;
  return fmt::format("{} {:.3f}/{:.3f}  {}  left {}", stage, value, target, rates, format_duration(left));
}

Progress::Progress(std::string stage, double target, EndEstimate end)
    : stage_(std::move(stage)), target_(target), end_(end), tty_(isatty(fileno(stderr)) != 0) {
  start_ = last_ = std::chrono::steady_clock::now();
}

void Progress::update(double value, long steps, double particle_steps, const std::string& extra) {
  const auto now = std::chrono::steady_clock::now();
  if (start_value_ < 0) start_value_ = value;
  if (tty_ ? shown_ && now - last_ < std::chrono::milliseconds(500) : now - last_ < std::chrono::seconds(60))
    return;
  last_ = now;
  shown_ = true;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const std::string text =
      progress_text(stage_, value, target_, start_value_, elapsed, steps, particle_steps, extra, end_);
  std::fprintf(stderr, tty_ ? "\r%s   " : "%s\n", text.c_str());
  std::fflush(stderr);
}

void Progress::finish() {
  if (tty_ && shown_) std::fprintf(stderr, "\n");
  shown_ = false;
}

}  // namespace wetgran
