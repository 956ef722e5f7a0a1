#include "engine/dynamics/integrator.hpp"

#include <cmath>
#include <sstream>

#include "engine/common/input_error.hpp"
#include "engine/dynamics/cvode_integrator.hpp"
#include "engine/dynamics/dormand_prince.hpp"

namespace tkasim {
namespace {

void requireOption(bool condition, const char* key, const std::string& requirement, double value) {
  if (condition) return;
  std::ostringstream out;
  out.precision(10);
  out << "integrator option must be " << requirement << " (got " << value << ")";
  throw InputError(out.str(), {}, 0, key);
}

}  // namespace

void validateIntegratorOptions(const IntegratorOptions& options, int size) {
  TKASIM_DEMAND(size >= 0);
  requireOption(options.rel_tol >= 0.0 && options.rel_tol < 1.0, "rel_tol", "in [0, 1)",
                options.rel_tol);
  requireOption(options.abs_tol > 0.0 && std::isfinite(options.abs_tol), "abs_tol",
                "finite and > 0", options.abs_tol);
  if (options.abs_tol_per_state.size() != 0) {
    if (options.abs_tol_per_state.size() != size) {
      throw InputError("integrator option has " + std::to_string(options.abs_tol_per_state.size()) +
                           " entries but the system has " + std::to_string(size) + " states",
                       {}, 0, "abs_tol_per_state");
    }
    for (Eigen::Index i = 0; i < options.abs_tol_per_state.size(); ++i) {
      const double tol = options.abs_tol_per_state[i];
      requireOption(tol > 0.0 && std::isfinite(tol), "abs_tol_per_state",
                    "finite and > 0 in every entry (entry " + std::to_string(i) + ")", tol);
    }
  }
  requireOption(std::isfinite(options.initial_step), "initial_step", "finite (<= 0: estimated)",
                options.initial_step);
  requireOption(options.max_step > 0.0, "max_step", "> 0 [s]", options.max_step);
  requireOption(options.min_step >= 0.0 && options.min_step < options.max_step, "min_step",
                ">= 0 [s] and < max_step", options.min_step);
  requireOption(options.max_steps > 0, "max_steps", "> 0", static_cast<double>(options.max_steps));
  requireOption(options.max_order >= 1 && options.max_order <= 5, "max_order", "in 1..5",
                options.max_order);
}

std::unique_ptr<Integrator> makeIntegrator(IntegratorKind kind, OdeSystem& system,
                                           const IntegratorOptions& options) {
  switch (kind) {
    case IntegratorKind::DormandPrince45:
      return std::make_unique<DormandPrince45>(system, options);
    case IntegratorKind::CvodeBdf:
      return std::make_unique<CvodeBdf>(system, options);
  }
  failDemand("kind is a valid IntegratorKind", __FILE__, __LINE__);
}

std::string toString(IntegratorKind kind) {
  switch (kind) {
    case IntegratorKind::DormandPrince45:
      return "dopri45";
    case IntegratorKind::CvodeBdf:
      return "cvode_bdf";
  }
  failDemand("kind is a valid IntegratorKind", __FILE__, __LINE__);
}

IntegratorKind parseIntegratorKind(const std::string& name) {
  for (IntegratorKind kind : {IntegratorKind::DormandPrince45, IntegratorKind::CvodeBdf}) {
    if (name == toString(kind)) return kind;
  }
  throw InputError("unknown integrator '" + name + "'; valid names: dopri45, cvode_bdf");
}

}  // namespace tkasim
