// Analytic ODE systems shared by the integrator tests and benchmarks (as Drake's
// systems/analysis/test_utilities): each is an OdeSystem with its closed-form solution and/or an
// invariant. SI units throughout. Every system counts its calcDerivative calls and records the
// latest time it was asked about, so tests can check the integrators' bookkeeping and that they
// never evaluate past t_out.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "engine/dynamics/ode_system.hpp"

namespace tkasim::test {

// Common bookkeeping: number of calls and the largest t seen.
class CountingSystem : public OdeSystem {
 public:
  long calls() const { return calls_; }
  double getMaxTimeSeen() const { return max_time_seen_; }
  void resetCounters() {
    calls_ = 0;
    max_time_seen_ = -std::numeric_limits<double>::infinity();
  }

 protected:
  void count(double t) {
    ++calls_;
    max_time_seen_ = std::max(max_time_seen_, t);
  }

 private:
  long calls_ = 0;
  double max_time_seen_ = -std::numeric_limits<double>::infinity();
};

// Free fall of a point mass: y = [z (m, up), v (m/s)], z' = v, v' = -g.
// Exact: z = z0 + v0 t - g t^2 / 2, v = v0 - g t. Invariant: E/m = v^2/2 + g z [J/kg].
class FreeFall : public CountingSystem {
 public:
  explicit FreeFall(double g = 9.81) : g_(g) {}
  int size() const override { return 2; }
  bool calcDerivative(double t, const double* y, double* ydot) override {
    count(t);
    ydot[0] = y[1];
    ydot[1] = -g_;
    return true;
  }
  Eigen::Vector2d calcExactState(double t, const Eigen::Vector2d& y0) const {
    return {y0[0] + y0[1] * t - 0.5 * g_ * t * t, y0[1] - g_ * t};
  }
  double calcSpecificEnergy(const Eigen::VectorXd& y) const {
    return 0.5 * y[1] * y[1] + g_ * y[0];
  }

 private:
  double g_;  // [m/s^2]
};

// Free fall whose derivative cannot be evaluated below the floor z < 0 (it "leaves the model's
// domain" there): calcDerivative returns false. From z0 > 0 at rest the fall reaches the floor at
// t_floor = sqrt(2 z0 / g).
class FreeFallAboveFloor : public FreeFall {
 public:
  bool calcDerivative(double t, const double* y, double* ydot) override {
    if (y[0] < 0.0) {
      count(t);
      return false;
    }
    return FreeFall::calcDerivative(t, y, ydot);
  }
};

// Linear spring-damper mass: y = [x (m), v (m/s)], m x'' + c x' + k x = 0 with m > 0, k > 0,
// 0 <= c < 2 sqrt(k m) (underdamped). With w0 = sqrt(k/m), zeta = c / (2 sqrt(k m)),
// s = zeta w0, wd = w0 sqrt(1 - zeta^2):
//   x = e^{-s t} (x0 cos wd t + (v0 + s x0) / wd sin wd t),
//   v = e^{-s t} (v0 cos wd t - (w0^2 x0 + s v0) / wd sin wd t).
// Energy E = m v^2 / 2 + k x^2 / 2 [J], dE/dt = -c v^2 <= 0 (conserved when c = 0).
class SpringMass : public CountingSystem {
 public:
  SpringMass(double mass, double stiffness, double damping)
      : m_(mass), k_(stiffness), c_(damping) {}
  int size() const override { return 2; }
  bool calcDerivative(double t, const double* y, double* ydot) override {
    count(t);
    ydot[0] = y[1];
    ydot[1] = -(k_ * y[0] + c_ * y[1]) / m_;
    return true;
  }
  double calcNaturalFrequency() const { return std::sqrt(k_ / m_); }  // w0 [rad/s]
  Eigen::Vector2d calcExactState(double t, const Eigen::Vector2d& y0) const {
    const double w0 = calcNaturalFrequency();
    const double zeta = c_ / (2.0 * std::sqrt(k_ * m_));
    const double s = zeta * w0, wd = w0 * std::sqrt(1.0 - zeta * zeta);
    const double decay = std::exp(-s * t), cw = std::cos(wd * t), sw = std::sin(wd * t);
    return {decay * (y0[0] * cw + (y0[1] + s * y0[0]) / wd * sw),
            decay * (y0[1] * cw - (w0 * w0 * y0[0] + s * y0[1]) / wd * sw)};
  }
  double calcEnergy(const Eigen::VectorXd& y) const {
    return 0.5 * m_ * y[1] * y[1] + 0.5 * k_ * y[0] * y[0];
  }

 private:
  double m_, k_, c_;  // [kg], [N/m], [N s/m]
};

// Simple (nonlinear) pendulum: y = [theta (rad, from hanging), omega (rad/s)],
// theta'' = -(g / L) sin theta. No closed form in elementary functions; invariant:
// E = m L^2 omega^2 / 2 + m g L (1 - cos theta) [J].
class Pendulum : public CountingSystem {
 public:
  Pendulum(double mass, double length, double g = 9.81) : m_(mass), l_(length), g_(g) {}
  int size() const override { return 2; }
  bool calcDerivative(double t, const double* y, double* ydot) override {
    count(t);
    ydot[0] = y[1];
    ydot[1] = -(g_ / l_) * std::sin(y[0]);
    return true;
  }
  double calcEnergy(const Eigen::VectorXd& y) const {
    return 0.5 * m_ * l_ * l_ * y[1] * y[1] + m_ * g_ * l_ * (1.0 - std::cos(y[0]));
  }

 private:
  double m_, l_, g_;  // [kg], [m], [m/s^2]
};

// Stiff linear system y' = A y, A = -(l1 P1 + l2 P2) with the projectors
// P1 = [1 1; 1 1] / 2 and P2 = [1 -1; -1 1] / 2, i.e. A = -1/2 [l1+l2, l1-l2; l1-l2, l1+l2],
// eigenvalues -l1 (eigenvector [1, 1]) and -l2 (eigenvector [1, -1]), stiffness ratio l2 / l1.
// Exact: y = a e^{-l1 t} [1, 1] + b e^{-l2 t} [1, -1], a = (y0_0 + y0_1) / 2,
// b = (y0_0 - y0_1) / 2. Rates l1, l2 in 1/s.
class StiffLinear : public CountingSystem {
 public:
  StiffLinear(double l1, double l2) : l1_(l1), l2_(l2) {}
  int size() const override { return 2; }
  bool calcDerivative(double t, const double* y, double* ydot) override {
    count(t);
    const double p = 0.5 * (l1_ + l2_), q = 0.5 * (l1_ - l2_);
    ydot[0] = -(p * y[0] + q * y[1]);
    ydot[1] = -(q * y[0] + p * y[1]);
    return true;
  }
  Eigen::Vector2d calcExactState(double t, const Eigen::Vector2d& y0) const {
    const double a = 0.5 * (y0[0] + y0[1]) * std::exp(-l1_ * t);
    const double b = 0.5 * (y0[0] - y0[1]) * std::exp(-l2_ * t);
    return {a + b, a - b};
  }

 private:
  double l1_, l2_;  // [1/s]
};

// A system that throws from calcDerivative once t > t_throw (a bug in a model, say): the
// integrators must let the exception out (through CVODE's C code too) without leaking or hanging.
class ThrowingDecay : public CountingSystem {
 public:
  explicit ThrowingDecay(double t_throw) : t_throw_(t_throw) {}
  int size() const override { return 1; }
  bool calcDerivative(double t, const double* y, double* ydot) override {
    count(t);
    if (t > t_throw_) throw std::runtime_error("ThrowingDecay: t past t_throw");
    ydot[0] = -y[0];
    return true;
  }

 private:
  double t_throw_;  // [s]
};

}  // namespace tkasim::test
