// A Hill-type muscle-tendon unit with a rigid tendon, in the manner of OpenSim's
// Millard2012EquilibriumMuscle (Millard et al. 2013, J Biomech Eng 135:021005), the class of
// dm.osim's muscles, with its curves (muscle_curves.hpp) and its fixed-width pennation model:
//   fibre length along the tendon  l_x = L_MT - L_TS                         [m]
//   fibre length                   l_M = sqrt(l_x^2 + h^2),  h = l_opt sin(alpha_opt)
//   cos(alpha) = l_x / l_M (0 when l_x <= 0: the fibre cannot pull along the tendon)
//   tendon force                   F = F_max (a f_L(l_M / l_opt) + f_PE(l_M / l_opt)) cos(alpha)
// with F_max the maximum isometric force [N], l_opt the optimal fibre length, L_TS the tendon
// slack length, alpha_opt the pennation at optimal length and a the activation in [0, 1].
// Rigid tendon: at the passive flexion's forces (a = 0.02, i.e. F up to about 2 % of F_max)
// Millard's tendon (strain 0.049 at F_max, toe to 2/3 F_max) stretches by well under 1 % of its
// slack length, a few percent of the fibre length. Isometric: no force-velocity factor (at
// the passive flexion's 45 deg/s the hamstrings' fibres move at about 2 % of their maximum
// contraction velocity, 10 l_opt/s); no fibre damping (dm.osim: none).
// The force acts along the path: on the origin towards the insertion and on the insertion
// towards the origin, T = F >= 0, so that a path of length L(q) does the work -F dL.
#pragma once

#include "engine/model/muscle_curves.hpp"

namespace tkasim {

struct HillMuscleParameters {
  double max_isometric_force = 0;   // F_max [N]
  double optimal_fiber_length = 0;  // l_opt [m]
  double tendon_slack_length = 0;   // L_TS [m]
  double pennation_at_optimal = 0;  // alpha_opt [rad]
  double active_minimum_value = 0;  // floor of f_L (dm.osim: 0)
};

struct HillMuscleState {
  double force = 0;              // F along the tendon [N]
  double fiber_length_norm = 0;  // l_M / l_opt
  double cos_pennation = 1;
  double active = 0, passive = 0;  // f_L and f_PE at l_M / l_opt
};

class HillMuscle {
 public:
  explicit HillMuscle(const HillMuscleParameters& p);
  // At a muscle-tendon length L_MT [m] and activation a.
  HillMuscleState calcState(double length, double activation) const;
  const HillMuscleParameters& parameters() const { return p_; }

 private:
  HillMuscleParameters p_;
  SegmentedQuinticCurve active_, passive_;
};

}  // namespace tkasim
