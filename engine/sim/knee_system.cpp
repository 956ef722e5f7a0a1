#include "engine/sim/knee_system.hpp"

namespace tkasim {

KneeSystem::KneeSystem(const KneeModel& model, const Activity& activity)
    : model_(model), activity_(activity), data_(model), jacobian_(model, activity) {}

bool KneeSystem::calcDerivative(double t, const double* y, double* ydot) {
  return evaluate(t, y, ydot);
}

bool KneeSystem::calcJacobian(double t, const double* y, double* jacobian) {
  Eigen::Map<KneeJacobianMatrix> J(jacobian);
  KneeJacobianMatrix work;
  if (!jacobian_.calc(t, y, calibration_, work)) return false;
  J = work;
  return true;
}

bool KneeSystem::evaluate(double t, const double* y, double* ydot, bool time_contact) {
  calcBodyMotions(model_, t, activity_.calcTibiaMotion(t), y, data_);
  calcControl(model_, t, activity_.calcTarget(t), y, data_);
  calcKneeLoads(model_, calibration_, data_.control.drive, data_, time_contact);
  return calcStateDerivative(model_, y, data_, ydot);
}

}  // namespace tkasim
