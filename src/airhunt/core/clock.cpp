#include "airhunt/core/clock.hpp"

#include <limits>
#include <stdexcept>
#include <string>

namespace airhunt {

void SimClock::SetSeconds(double t_s) {
  if (!(t_s >= now_s_)) {
    throw std::invalid_argument("SimClock::SetSeconds: time would go backwards from " +
                                std::to_string(now_s_) + " s to " + std::to_string(t_s) + " s");
  }
  now_s_ = t_s;
}

void SimClock::Advance(double dt_s) {
  if (!(dt_s >= 0.0)) {
    throw std::invalid_argument("SimClock::Advance: negative step " + std::to_string(dt_s) + " s");
  }
  now_s_ += dt_s;
}

double Deadline::RemainingSeconds() const {
  if (clock_ == nullptr) return std::numeric_limits<double>::infinity();
  return end_s_ - clock_->NowSeconds();
}

}  // namespace airhunt
