// The knee as a first-order ODE system (engine/MODEL.md sections 2, 4-6): the dynamic solver's
// driver of the stages of knee_stages.hpp. Each right-hand side at (t, y) runs
//   calcBodyMotions (tibia prescribed by the activity at t) -> calcControl (quadriceps force
//   from the flexion speed error, VM share) -> calcKneeLoads (contact, ligaments, muscles,
//   external loads) -> calcStateDerivative,
// on its own KneeData (data() holds the last evaluation, for the outputs). The state layout
// is in knee_state.hpp. Its Jacobian is assembled by stages, contact analytically
// (knee_jacobian.hpp).
#pragma once

#include <utility>

#include "engine/dynamics/ode_system.hpp"
#include "engine/sim/activity.hpp"
#include "engine/sim/knee_jacobian.hpp"
#include "engine/sim/knee_stages.hpp"

namespace tkasim {

class KneeSystem : public OdeSystem {
 public:
  KneeSystem(const KneeModel& model, const Activity& activity);

  int size() const override { return kStateSize; }
  bool calcDerivative(double t, const double* y, double* ydot) override;
  // J = df/dy by stages (knee_jacobian.hpp), column-major 34 x 34.
  bool providesJacobian() const override { return true; }
  bool calcJacobian(double t, const double* y, double* jacobian) override;
  // Evaluates at (t, y) into data(); with time_contact the wall time of the contact stage is
  // measured (data().contact_seconds). Returns false on a non-finite derivative.
  bool evaluate(double t, const double* y, double* ydot, bool time_contact = false);
  const KneeData& data() const { return data_; }

  // Rest lengths and the hip's rest position (set by findInitialPose).
  void setCalibration(KneeCalibration calibration) { calibration_ = std::move(calibration); }
  const KneeCalibration& calibration() const { return calibration_; }
  const KneeModel& model() const { return model_; }
  const Activity& activity() const { return activity_; }

 private:
  const KneeModel& model_;
  const Activity& activity_;
  KneeCalibration calibration_;
  KneeData data_;
  KneeJacobian jacobian_;
};

}  // namespace tkasim
