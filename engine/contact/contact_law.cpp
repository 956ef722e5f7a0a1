#include "engine/contact/contact_law.hpp"

#include <cmath>

#include "engine/common/input_error.hpp"

namespace tkasim {
namespace {
constexpr double kReferenceDepth = 1e-3;  // d0 of the power law [m]
}

double ContactLaw::calcFoundationStiffness() const {
  const double nu = poissons_ratio;
  return youngs_modulus * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu)) / thickness;
}

// The exponents of the original model (m = 1, 2) avoid std::pow (the contact hot path).
double ContactLaw::calcPressure(double d) const {
  if (kind == ContactLawKind::ElasticFoundation) return calcFoundationStiffness() * d;
  const double x = d / kReferenceDepth;
  if (power_exponent == 1.0) return power_stiffness * x;
  if (power_exponent == 2.0) return power_stiffness * (x * x);
  return power_stiffness * std::pow(x, power_exponent);
}

double ContactLaw::calcEnergyDensity(double d) const {
  if (kind == ContactLawKind::ElasticFoundation) return 0.5 * calcFoundationStiffness() * d * d;
  const double x = d / kReferenceDepth;
  const double scale = power_stiffness * kReferenceDepth;
  if (power_exponent == 1.0) return scale * (x * x) / 2.0;
  if (power_exponent == 2.0) return scale * (x * x * x) / 3.0;
  return scale * std::pow(x, power_exponent + 1.0) / (power_exponent + 1.0);
}

void ContactLaw::validate() const {
  // Written so that NaN fails every check; infinities are rejected as well.
  auto finite = [](double x) { return std::isfinite(x); };
  throwUnless(youngs_modulus > 0 && finite(youngs_modulus),
              "contact law: youngs_modulus must be > 0 and finite");
  throwUnless(poissons_ratio >= 0 && poissons_ratio < 0.5,
              "contact law: poissons_ratio must be in [0, 0.5)");
  throwUnless(thickness > 0 && finite(thickness), "contact law: thickness must be > 0 and finite");
  throwUnless(power_stiffness > 0 && finite(power_stiffness),
              "contact law: power_stiffness must be > 0 and finite");
  throwUnless(power_exponent >= 1.0 && finite(power_exponent),
              "contact law: power_exponent must be >= 1 and finite");
  throwUnless(damping >= 0 && finite(damping), "contact law: damping must be >= 0 and finite");
  throwUnless(friction >= 0 && finite(friction), "contact law: friction must be >= 0 and finite");
  throwUnless(slip_velocity > 0 && finite(slip_velocity),
              "contact law: slip_velocity must be > 0 and finite");
}

}  // namespace tkasim
