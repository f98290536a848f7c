#pragma once
/// @file
/// Time sources. Algorithms never read wall time themselves (STYLE.md habit 6): they are handed a
/// Clock, so the same code runs in simulated time (deterministic) and in real time.

#include <chrono>

namespace airhunt {

/// A monotonic source of seconds. Only differences between readings are meaningful.
class Clock {
 public:
  virtual ~Clock() = default;
  [[nodiscard]] virtual double NowSeconds() const = 0;
};

/// Simulated time: it moves only when told to. Used by the sim executor and by tests.
class SimClock final : public Clock {
 public:
  explicit SimClock(double start_s = 0.0) : now_s_(start_s) {}
  [[nodiscard]] double NowSeconds() const override { return now_s_; }
  /// Sets the time; throws std::invalid_argument when it would go backwards.
  void SetSeconds(double t_s);
  /// Moves time forward by dt_s >= 0; throws std::invalid_argument for a negative step.
  void Advance(double dt_s);

 private:
  double now_s_;
};

/// std::chrono::steady_clock, seconds since this object was made.
class SteadyClock final : public Clock {
 public:
  SteadyClock() : origin_(std::chrono::steady_clock::now()) {}
  [[nodiscard]] double NowSeconds() const override {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - origin_).count();
  }

 private:
  std::chrono::steady_clock::time_point origin_;
};

/// A point in time after which work should stop; an unset deadline never expires.
class Deadline {
 public:
  Deadline() = default;  ///< never expires
  Deadline(const Clock& clock, double budget_s) : clock_(&clock), end_s_(clock.NowSeconds() + budget_s) {}
  [[nodiscard]] bool Expired() const { return clock_ != nullptr && clock_->NowSeconds() >= end_s_; }
  [[nodiscard]] double RemainingSeconds() const;
  [[nodiscard]] bool IsSet() const { return clock_ != nullptr; }

 private:
  const Clock* clock_ = nullptr;
  double end_s_ = 0.0;
};

/// Measures elapsed seconds on a given clock (for the timings every result reports).
class Stopwatch {
 public:
  explicit Stopwatch(const Clock& clock) : clock_(&clock), start_s_(clock.NowSeconds()) {}
  [[nodiscard]] double ElapsedSeconds() const { return clock_->NowSeconds() - start_s_; }

 private:
  const Clock* clock_;
  double start_s_;
};

}  // namespace airhunt
