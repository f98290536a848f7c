#pragma once
/// @file
/// Executors drive the pathways' periodic tasks (DESIGN.md §4). Both run the same tasks:
///  * SimExecutor: a deterministic discrete-event loop in simulated time. Each task fires at
///    phase + k * period (integer k: no drift); a wake-up source (the VLM dispatcher's
///    NextDeliveryTime) adds one-shot events, so answers arrive exactly at t_request + latency.
///    Ties fire in registration order. Runs as fast as the CPU allows.
///  * RealTimeExecutor: the same schedule against a steady clock; the loop sleeps until the next
///    due task and runs on the calling thread, which thereby is the planning thread; blocking VLM
///    back ends run on the dispatcher's worker pool, so no task here ever waits for a model.
///    A task that overruns delays only itself: the next firing is the next period boundary after
///    now (missed periods are skipped, not replayed in a burst).

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "airhunt/core/clock.hpp"
#include "airhunt/core/status.hpp"

namespace airhunt::mission {

class Executor {
 public:
  using Task = std::function<void(double now_s)>;
  virtual ~Executor() = default;

  /// Adds a task firing at phase_s + k * period_s. Throws std::invalid_argument for period <= 0.
  /// Returns the task's index (for FireTimes()).
  int AddPeriodic(std::string name, double period_s, double phase_s, Task task);
  /// One-shot events: `next` returns the next wake-up time (or nullopt), `task` handles it.
  void SetWakeupSource(std::function<std::optional<double>()> next, Task task);
  /// Runs until `done()` is true (checked after every event) or the clock passes end_s.
  virtual void Run(const std::function<bool()>& done, double end_s) = 0;
  [[nodiscard]] virtual const Clock& clock() const = 0;
  /// When task `index` fired, on the executor's clock (only when recording is on).
  [[nodiscard]] const std::vector<double>& FireTimes(int index) const { return tasks_.at(index).fired_s; }
  void set_record_fire_times(bool on) { record_ = on; }
  [[nodiscard]] std::uint64_t events() const { return events_; }

 protected:
  struct Periodic {
    std::string name;
    double period_s = 0.0;
    double phase_s = 0.0;
    std::int64_t k = 0;  // next firing index
    Task task;
    std::vector<double> fired_s;
    [[nodiscard]] double Next() const { return phase_s + static_cast<double>(k) * period_s; }
  };
  /// Index of the periodic task due first (ties: lowest index), or -1 when none.
  [[nodiscard]] int EarliestTask() const;
  void Fire(int index, double now_s);

  std::vector<Periodic> tasks_;
  std::function<std::optional<double>()> wakeup_next_;
  Task wakeup_task_;
  bool record_ = false;
  std::uint64_t events_ = 0;
};

class SimExecutor final : public Executor {
 public:
  explicit SimExecutor(double start_s = 0.0) : clock_(start_s) {}
  void Run(const std::function<bool()>& done, double end_s) override;
  [[nodiscard]] const Clock& clock() const override { return clock_; }

 private:
  SimClock clock_;
};

class RealTimeExecutor final : public Executor {
 public:
  RealTimeExecutor() = default;
  void Run(const std::function<bool()>& done, double end_s) override;
  [[nodiscard]] const Clock& clock() const override { return clock_; }

 private:
  SteadyClock clock_;
};

}  // namespace airhunt::mission
