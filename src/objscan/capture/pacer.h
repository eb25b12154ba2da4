// Plays media time at a rate: wait(t) returns when (t - t_first) / rate of
// wall time has passed since the first call (rate 0: at once, lock-step).
// Internal to capture's replay and synth devices.
#pragma once

#include <chrono>
#include <optional>
#include <thread>

namespace objscan::capture::detail {

class Pacer {
 public:
  explicit Pacer(double rate) : rate_(rate) {}

  void wait(double media_time_s) {
    using Clock = std::chrono::steady_clock;
    if (rate_ <= 0.0) return;
    if (!start_) {
      start_ = Clock::now();
      first_s_ = media_time_s;
      return;
    }
    const auto due = *start_ + std::chrono::duration_cast<Clock::duration>(
                                   std::chrono::duration<double>((media_time_s - first_s_) / rate_));
    std::this_thread::sleep_until(due);
  }
  // Starts the clock again at the next wait() (after a pause).
  void restart() { start_.reset(); }

 private:
  double rate_;
  std::optional<std::chrono::steady_clock::time_point> start_;
  double first_s_ = 0.0;
};

}  // namespace objscan::capture::detail
