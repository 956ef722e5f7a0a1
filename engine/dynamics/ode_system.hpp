// A first-order ODE system y' = f(t, y) of fixed size, as the integrators see it.
// calcDerivative returns false when f cannot be evaluated at (t, y) (a NaN, a state that left
// the model's domain): the integrator then retries with a smaller step or reports failure.
#pragma once

namespace tkasim {

class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  virtual int size() const = 0;
  virtual bool calcDerivative(double t, const double* y, double* ydot) = 0;
};

}  // namespace tkasim
