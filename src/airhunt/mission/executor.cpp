#include "airhunt/mission/executor.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>

namespace airhunt::mission {

int Executor::AddPeriodic(std::string name, double period_s, double phase_s, Task task) {
  if (!(period_s > 0.0) || !std::isfinite(period_s) || !std::isfinite(phase_s)) {
    throw std::invalid_argument("Executor::AddPeriodic: task '" + name + "' period " + std::to_string(period_s) +
                                " s must be finite and > 0");
  }
  Periodic p;
  p.name = std::move(name);
  p.period_s = period_s;
  p.phase_s = phase_s;
  p.task = std::move(task);
  tasks_.push_back(std::move(p));
  return static_cast<int>(tasks_.size()) - 1;
}

void Executor::SetWakeupSource(std::function<std::optional<double>()> next, Task task) {
  wakeup_next_ = std::move(next);
  wakeup_task_ = std::move(task);
}

int Executor::EarliestTask() const {
  int best = -1;
  for (int i = 0; i < static_cast<int>(tasks_.size()); ++i) {
    if (best < 0 || tasks_[i].Next() < tasks_[best].Next()) best = i;
  }
  return best;
}

void Executor::Fire(int index, double now_s) {
  Periodic& p = tasks_[index];
  if (record_) p.fired_s.push_back(now_s);
  ++events_;
  p.task(now_s);
}

void SimExecutor::Run(const std::function<bool()>& done, double end_s) {
  while (!done()) {
    const int i = EarliestTask();
    double t_task = i >= 0 ? tasks_[i].Next() : std::numeric_limits<double>::infinity();
    std::optional<double> t_wake = wakeup_next_ ? wakeup_next_() : std::nullopt;
    // A wake-up in the past (answer already due) fires now.
    if (t_wake) t_wake = std::max(*t_wake, clock_.NowSeconds());
    const bool wake_first = t_wake && *t_wake < t_task;
    const double t = wake_first ? *t_wake : t_task;
    if (!std::isfinite(t) || t > end_s) {
      if (std::isfinite(end_s) && end_s > clock_.NowSeconds()) clock_.SetSeconds(end_s);
      return;
    }
    clock_.SetSeconds(t);
    if (wake_first) {
      ++events_;
      wakeup_task_(t);
    } else {
      ++tasks_[i].k;
      Fire(i, t);
    }
  }
}

void RealTimeExecutor::Run(const std::function<bool()>& done, double end_s) {
  // Times are readings of clock_ (zero when the executor was made), the time base the
  // dispatcher stamps answers with.
  while (!done()) {
    const int i = EarliestTask();
    if (i < 0) return;
    const double t = tasks_[i].Next();
    if (t > end_s) return;
    const double wait_s = t - clock_.NowSeconds();
    if (wait_s > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(wait_s));
    const double now = clock_.NowSeconds();
    Periodic& p = tasks_[i];
    // Skip the periods that passed while another task ran long.
    p.k = std::max<std::int64_t>(p.k + 1, static_cast<std::int64_t>(std::floor((now - p.phase_s) / p.period_s)) + 1);
    Fire(i, now);
    if (wakeup_task_) {
      // Blocking back ends' answers are not predictable: the wake-up task polls every event.
      ++events_;
      wakeup_task_(clock_.NowSeconds());
    }
  }
}

}  // namespace airhunt::mission
