#pragma once
// The progress line of a long run: strain reached, speed, time left. On a terminal (stderr is a
// tty) it is rewritten in place at most twice a second; elsewhere (a sweep job's log, a batch
// system's output file) a full line is written once a minute, so that logs show how far a run got.
#include <chrono>
#include <string>

namespace wetgran {

/// Whether the end of a stage can be foreseen from its progress so far. The strain of a run
/// grows at a steady rate toward its end: `linear` extrapolates the time left. A compression
/// ends when its grains come to rest, which its solid fraction does not foretell: `unknown`
/// shows the time elapsed instead of a time left.
enum class EndEstimate { linear, unknown };

/// One progress line: "stage value/target  S steps/s  R particle-steps/s  extra  left T", or,
/// with EndEstimate::unknown, "stage value  S steps/s  R particle-steps/s  extra  elapsed T".
/// `start` is the value when the stage started, `elapsed` its wall time in s.
std::string progress_text(const std::string& stage, double value, double target, double start, double elapsed,
                          long steps, double particle_steps, const std::string& extra, EndEstimate end);

class Progress {
 public:
  Progress(std::string stage, double target, EndEstimate end = EndEstimate::linear);
  /// value reached (strain, or solid fraction while packing), steps and particle-steps so far.
  void update(double value, long steps, double particle_steps, const std::string& extra = "");
  void finish();
  [[nodiscard]] bool on_terminal() const { return tty_; }

 private:
  std::string stage_;
  double target_;
  EndEstimate end_;
  bool tty_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_, last_;
  double start_value_ = -1.0;
};

std::string format_duration(double seconds);

}  // namespace wetgran
