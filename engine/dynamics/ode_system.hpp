// A first-order ODE system y' = f(t, y) of fixed size, as the integrators see it.
// t is in seconds; y and ydot hold size() entries each, ydot_i in (unit of y_i)/s.
// calcDerivative returns false when f cannot be evaluated at (t, y) (a NaN, a state that left
// the model's domain): the integrator then retries with a smaller step or reports failure.
// The integrators call f at trial points off the accepted trajectory (Runge-Kutta stages,
// Newton iterates, difference-quotient Jacobian columns), in any order: f must be a function of
// (t, y) alone, with no state carried from one call to the next, for results to be
// deterministic and the error control to be meaningful.
#pragma once

namespace tkasim {

class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  virtual int size() const = 0;
  virtual bool calcDerivative(double t, const double* y, double* ydot) = 0;
  // Systems that can form J = df/dy themselves (cheaper than n difference quotients) say so and
  // write it column-major (size() x size(), leading dimension size()) at (t, y); false: J cannot
  // be evaluated there (the integrator treats it like a failed derivative). The integrators use
  // it when IntegratorOptions::jacobian asks for it (integrator.hpp).
  virtual bool providesJacobian() const { return false; }
  virtual bool calcJacobian(double /*t*/, const double* /*y*/, double* /*jacobian*/) {
    return false;
  }
};

}  // namespace tkasim
