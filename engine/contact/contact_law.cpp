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

double ContactLaw::calcPressure(double d) const {
  if (kind == ContactLawKind::ElasticFoundation) return calcFoundationStiffness() * d;
  if (power_exponent == 1.0) return power_stiffness * d / kReferenceDepth;
  return power_stiffness * std::pow(d / kReferenceDepth, power_exponent);
}

double ContactLaw::calcEnergyDensity(double d) const {
  if (kind == ContactLawKind::ElasticFoundation) return 0.5 * calcFoundationStiffness() * d * d;
  return power_stiffness * kReferenceDepth * std::pow(d / kReferenceDepth, power_exponent + 1.0) /
         (power_exponent + 1.0);
}

void ContactLaw::validate() const {
  throwUnless(youngs_modulus > 0, "contact law: youngs_modulus must be > 0");
  throwUnless(poissons_ratio >= 0 && poissons_ratio < 0.5,
              "contact law: poissons_ratio must be in [0, 0.5)");
  throwUnless(thickness > 0, "contact law: thickness must be > 0");
  throwUnless(power_stiffness > 0, "contact law: power_stiffness must be > 0");
  throwUnless(power_exponent >= 1.0, "contact law: power_exponent must be >= 1");
  throwUnless(damping >= 0, "contact law: damping must be >= 0");
  throwUnless(friction >= 0, "contact law: friction must be >= 0");
  throwUnless(slip_velocity > 0, "contact law: slip_velocity must be > 0");
}

}  // namespace tkasim
