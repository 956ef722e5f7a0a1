#include "engine/sim/flexion_controller.hpp"

#include <algorithm>

namespace tkasim {

FlexionControllerOutput calcFlexionController(const FlexionControllerGains& g, double integral,
                                              double filteredSpeed, double speed,
                                              double desiredSpeed, double desiredAcceleration) {
  const double error = speed - desiredSpeed;
  const double accelEstimate = (speed - filteredSpeed) / g.filter_time;
  const double raw = integral + g.kp * error + g.kd * (accelEstimate - desiredAcceleration);
  FlexionControllerOutput out;
  out.force = std::clamp(raw, 0.0, g.max_force);
  out.saturated = raw >= g.max_force;
  const bool windingUp = (raw >= g.max_force && error > 0) || (raw <= 0 && error < 0);
  out.integral_rate = windingUp ? 0.0 : g.ki * error;
  out.filter_rate = (speed - filteredSpeed) / g.filter_time;
  return out;
}

}  // namespace tkasim
