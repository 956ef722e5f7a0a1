#include "engine/model/muscle_hill.hpp"

#include <cmath>

#include "engine/common/input_error.hpp"

namespace tkasim {

HillMuscle::HillMuscle(const HillMuscleParameters& p)
    : p_(p),
      active_(makeActiveForceLengthCurve(p.active_minimum_value)),
      passive_(makePassiveForceLengthCurve()) {
  throwUnless(p.max_isometric_force > 0 && p.optimal_fiber_length > 0 &&
                  p.tendon_slack_length >= 0 && p.pennation_at_optimal >= 0 &&
                  p.pennation_at_optimal < 1.5,
              "Hill muscle: needs F_max > 0, l_opt > 0, L_TS >= 0 and 0 <= alpha_opt < 1.5 rad");
}

HillMuscleState HillMuscle::calcState(double length, double activation) const {
  HillMuscleState s;
  const double h = p_.optimal_fiber_length * std::sin(p_.pennation_at_optimal);
  const double along = length - p_.tendon_slack_length;
  const double fiber = std::sqrt(along * along + h * h);
  s.fiber_length_norm = fiber / p_.optimal_fiber_length;
  s.cos_pennation = along > 0 ? along / fiber : 0;
  s.active = active_.value(s.fiber_length_norm);
  s.passive = passive_.value(s.fiber_length_norm);
  s.force = p_.max_isometric_force * (activation * s.active + s.passive) * s.cos_pennation;
  return s;
}

}  // namespace tkasim
