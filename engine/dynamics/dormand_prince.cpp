#include "engine/dynamics/dormand_prince.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "engine/common/input_error.hpp"

namespace tkasim {
namespace {

// Butcher tableau (Hairer, Norsett & Wanner, Table II.5.2).
constexpr double c2 = 1.0 / 5.0, c3 = 3.0 / 10.0, c4 = 4.0 / 5.0, c5 = 8.0 / 9.0;
constexpr double a21 = 1.0 / 5.0;
constexpr double a31 = 3.0 / 40.0, a32 = 9.0 / 40.0;
constexpr double a41 = 44.0 / 45.0, a42 = -56.0 / 15.0, a43 = 32.0 / 9.0;
constexpr double a51 = 19372.0 / 6561.0, a52 = -25360.0 / 2187.0, a53 = 64448.0 / 6561.0,
                 a54 = -212.0 / 729.0;
constexpr double a61 = 9017.0 / 3168.0, a62 = -355.0 / 33.0, a63 = 46732.0 / 5247.0,
                 a64 = 49.0 / 176.0, a65 = -5103.0 / 18656.0;
// 5th-order weights b (= row 7 of A, which makes the method FSAL; b2 = b7 = 0).
constexpr double b1 = 35.0 / 384.0, b3 = 500.0 / 1113.0, b4 = 125.0 / 192.0, b5 = -2187.0 / 6784.0,
                 b6 = 11.0 / 84.0;
// Error weights b - bhat (e2 = 0).
constexpr double e1 = 71.0 / 57600.0, e3 = -71.0 / 16695.0, e4 = 71.0 / 1920.0,
                 e5 = -17253.0 / 339200.0, e6 = 22.0 / 525.0, e7 = -1.0 / 40.0;

// Step-size controller constants (DOPRI5 defaults).
constexpr double kSafety = 0.9;
constexpr double kBeta = 0.04;                 // PI: exponent of err_prev
constexpr double kAlpha = 0.2 - 0.75 * kBeta;  // PI: exponent of err
constexpr double kRejectExponent = 0.2;        // 1 / (order of the embedded pair + 1)
constexpr double kMinFactor = 0.2, kMaxFactor = 10.0;
constexpr double kDerivativeFailureFactor = 0.25;
constexpr double kErrPrevFloor = 1e-4;

std::string formatDouble(double x) {
  std::ostringstream out;
  out.precision(10);
  out << x;
  return out.str();
}

}  // namespace

DormandPrince45::DormandPrince45(OdeSystem& system, const IntegratorOptions& options)
    : system_(system), options_(options) {
  const int n = system_.size();
  validateIntegratorOptions(options_, n);
  abs_tol_ = options_.abs_tol_per_state.size() == n
                 ? Eigen::VectorXd(options_.abs_tol_per_state)
                 : Eigen::VectorXd::Constant(n, options_.abs_tol);
  for (Eigen::VectorXd* v :
       {&y_, &k1_, &k2_, &k3_, &k4_, &k5_, &k6_, &k7_, &y_stage_, &y_new_, &err_}) {
    v->setZero(n);
  }
}

void DormandPrince45::reset(double t0, const Eigen::VectorXd& y0) {
  TKASIM_DEMAND(y0.size() == system_.size());
  TKASIM_DEMAND(std::isfinite(t0));
  t_ = t0;
  y_ = y0;
  h_ = options_.initial_step;  // <= 0: estimated on the first advanceTo
  err_prev_ = kErrPrevFloor;
  last_rejected_ = false;
  have_k1_ = false;
  started_ = true;
  failed_ = false;
  failure_message_.clear();
  stats_ = IntegratorStats{};
}

bool DormandPrince45::calcRhs(double t, const Eigen::VectorXd& y, Eigen::VectorXd& ydot) {
  ++stats_.rhs_evaluations;
  return system_.calcDerivative(t, y.data(), ydot.data()) && ydot.allFinite();
}

bool DormandPrince45::calcTrialStep(double h, double t_new) {
  y_stage_ = y_ + h * (a21 * k1_);
  if (!calcRhs(t_ + c2 * h, y_stage_, k2_)) return false;
  y_stage_ = y_ + h * (a31 * k1_ + a32 * k2_);
  if (!calcRhs(t_ + c3 * h, y_stage_, k3_)) return false;
  y_stage_ = y_ + h * (a41 * k1_ + a42 * k2_ + a43 * k3_);
  if (!calcRhs(t_ + c4 * h, y_stage_, k4_)) return false;
  y_stage_ = y_ + h * (a51 * k1_ + a52 * k2_ + a53 * k3_ + a54 * k4_);
  if (!calcRhs(t_ + c5 * h, y_stage_, k5_)) return false;
  y_stage_ = y_ + h * (a61 * k1_ + a62 * k2_ + a63 * k3_ + a64 * k4_ + a65 * k5_);
  if (!calcRhs(t_new, y_stage_, k6_)) return false;
  y_new_ = y_ + h * (b1 * k1_ + b3 * k3_ + b4 * k4_ + b5 * k5_ + b6 * k6_);
  if (!calcRhs(t_new, y_new_, k7_)) return false;
  err_ = h * (e1 * k1_ + e3 * k3_ + e4 * k4_ + e5 * k5_ + e6 * k6_ + e7 * k7_);
  return true;
}

double DormandPrince45::calcErrorNorm() const {
  double sum = 0.0;
  for (Eigen::Index i = 0; i < err_.size(); ++i) {
    const double scale =
        options_.rel_tol * std::max(std::abs(y_[i]), std::abs(y_new_[i])) + abs_tol_[i];
    const double r = err_[i] / scale;
    sum += r * r;
  }
  return err_.size() > 0 ? std::sqrt(sum / static_cast<double>(err_.size())) : 0.0;
}

double DormandPrince45::calcInitialStep() {
  // Hairer, Norsett & Wanner I, Sec. II.4 "Starting step size", with our weighted RMS norm:
  // h0 = 0.01 ||y0|| / ||f0||, then h1 from a difference estimate of ||y''|| so that
  // h1^5 max(||f0||, ||y''||) = 0.01; h = min(100 h0, h1, max_step).
  const auto rms = [&](const Eigen::VectorXd& v) {
    if (v.size() == 0) return 0.0;
    const Eigen::ArrayXd w = options_.rel_tol * y_.array().abs() + abs_tol_.array();
    return std::sqrt((v.array() / w).square().mean());
  };
  const double d0 = rms(y_), d1 = rms(k1_);
  double h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
  h0 = std::min(h0, options_.max_step);
  y_stage_ = y_ + h0 * k1_;
  if (!calcRhs(t_ + h0, y_stage_, k2_)) return std::max(h0 * 1e-3, options_.min_step);
  const double d2 = rms(k2_ - k1_) / h0;
  const double d12 = std::max(d1, d2);
  const double h1 = d12 <= 1e-15 ? std::max(1e-6, h0 * 1e-3) : std::pow(0.01 / d12, 1.0 / 5.0);
  return std::max(std::min({100.0 * h0, h1, options_.max_step}), options_.min_step);
}

AdvanceResult DormandPrince45::fail(std::string message, Eigen::VectorXd& y) {
  failed_ = true;
  failure_message_ = "dopri45: " + std::move(message);
  y = y_;
  return {false, failure_message_};
}

AdvanceResult DormandPrince45::advanceTo(double t_out, Eigen::VectorXd& y) {
  TKASIM_DEMAND(started_);
  TKASIM_DEMAND(t_out >= t_);  // also false for NaN
  if (failed_) {
    y = y_;
    return {false, failure_message_ + " (an earlier advanceTo failed; call reset())"};
  }
  try {
    return advanceSteps(t_out, y);
  } catch (...) {  // an exception from the system: stay failed until reset()
    failed_ = true;
    failure_message_ = "dopri45: the system threw an exception near t = " + formatDouble(t_) + " s";
    y = y_;
    throw;
  }
}

AdvanceResult DormandPrince45::advanceSteps(double t_out, Eigen::VectorXd& y) {
  if (!have_k1_) {
    if (!calcRhs(t_, y_, k1_)) {
      return fail(
          "the derivative cannot be evaluated at the initial state, t = " + formatDouble(t_) + " s",
          y);
    }
    have_k1_ = true;
    if (!(h_ > 0.0)) h_ = calcInitialStep();
  }

  long steps_this_call = 0;
  while (t_ < t_out) {
    if (steps_this_call >= options_.max_steps) {
      return fail("max_steps = " + std::to_string(options_.max_steps) +
                      " accepted steps taken without reaching t_out = " + formatDouble(t_out) +
                      " s (stopped at t = " + formatDouble(t_) + " s, step " + formatDouble(h_) +
                      " s)",
                  y);
    }
    const double h_proposed = std::min(h_, options_.max_step);
    double h = h_proposed;
    double t_new = t_ + h;
    // Stretch a step that would leave less than 1% of itself to go, but never beyond max_step.
    const bool clipped = t_out - t_ <= std::min(1.01 * h, options_.max_step);
    if (clipped) {
      h = t_out - t_;
      t_new = t_out;
    } else if (t_new == t_) {
      return fail("step " + formatDouble(h) + " s is below the resolution of t = " +
                      formatDouble(t_) + " s in double precision",
                  y);
    }

    if (!calcTrialStep(h, t_new)) {
      ++stats_.rejected_steps;
      last_rejected_ = true;
      h_ = kDerivativeFailureFactor * h;
      if (h_ < options_.min_step) {
        return fail(
            "the derivative cannot be evaluated (calcDerivative returned false or a "
            "non-finite value) within min_step = " +
                formatDouble(options_.min_step) + " s of t = " + formatDouble(t_) + " s",
            y);
      }
      continue;
    }

    const double err = calcErrorNorm();
    if (err <= 1.0) {
      t_ = t_new;
      y_.swap(y_new_);
      k1_.swap(k7_);  // FSAL
      ++stats_.steps;
      ++steps_this_call;
      const double growth =
          err > 0.0 ? kSafety * std::pow(err_prev_, kBeta) / std::pow(err, kAlpha) : kMaxFactor;
      double factor = std::clamp(growth, kMinFactor, kMaxFactor);
      if (last_rejected_) factor = std::min(factor, 1.0);
      double h_next = h * factor;
      // A step clipped to land on t_out says nothing against the step proposed before it.
      if (clipped && !last_rejected_) h_next = std::max(h_next, std::min(h_proposed, h * growth));
      h_ = std::min(h_next, options_.max_step);
      err_prev_ = std::max(err, kErrPrevFloor);
      last_rejected_ = false;
    } else {
      ++stats_.rejected_steps;
      last_rejected_ = true;
      const double factor = std::isfinite(err)
                                ? std::max(kMinFactor, kSafety * std::pow(err, -kRejectExponent))
                                : kMinFactor;
      h_ = h * factor;
      if (h_ < options_.min_step) {
        return fail("the error test failed with step " + formatDouble(h_) + " s < min_step = " +
                        formatDouble(options_.min_step) + " s at t = " + formatDouble(t_) +
                        " s (error norm " + formatDouble(err) + ")",
                    y);
      }
    }
  }
  y = y_;
  return {};
}

}  // namespace tkasim
