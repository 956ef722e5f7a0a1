// ContactLaw: pressure p(d) [Pa] and energy density W(d) = integral_0^d p [J/m^2]:
//   elastic foundation  p = k d,  k = E (1 - nu) / ((1 + nu)(1 - 2 nu) t)  [Pa/m]
//   power law           p = K (d / d0)^m,  d0 = 1 mm
// W' = p (finite differences), W = integral of p (quadrature), closed forms, and validation.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "engine/contact/contact_law.hpp"
#include "tests/support/analytic_clouds.hpp"

namespace tkasim {
namespace {
constexpr double kD0 = 1e-3;  // reference depth of the power law [m]

ContactLaw powerLaw(double K, double m) {
  ContactLaw law;
  law.kind = ContactLawKind::PowerLaw;
  law.power_stiffness = K;
  law.power_exponent = m;
  return law;
}

TEST(ContactLaw, FoundationStiffnessOfTheDmModel) {
  ContactLaw law;  // defaults: E 46.3 MPa, nu 0.46, t 5 mm
  const double k = 46.3e6 * 0.54 / (1.46 * 0.08) / 5e-3;
  EXPECT_NEAR(law.calcFoundationStiffness(), k, 1e-9 * k);
  EXPECT_NEAR(law.calcPressure(1e-4), k * 1e-4, 1e-9 * k * 1e-4);
  EXPECT_NEAR(law.calcEnergyDensity(1e-4), 0.5 * k * 1e-8, 1e-9 * k * 1e-8);
  // The stiffer, thinner layer of the older DM elastic-foundation model: 463 MPa, 3 mm.
  law.youngs_modulus = 463e6;
  law.thickness = 3e-3;
  EXPECT_NEAR(law.calcFoundationStiffness(), k * 10 * 5.0 / 3.0, 1e-9 * k * 50 / 3);
}

TEST(ContactLaw, PowerLawClosedForms) {
  const double K = 3e7;
  for (double m : {1.0, 2.0, 1.5, 3.0}) {
    const ContactLaw law = powerLaw(K, m);
    for (double d : {1e-6, 2e-4, 1e-3, 3e-3}) {
      const double p = K * std::pow(d / kD0, m);
      const double W = K * kD0 * std::pow(d / kD0, m + 1) / (m + 1);
      EXPECT_NEAR(law.calcPressure(d), p, 1e-14 * p) << "m " << m << " d " << d;
      EXPECT_NEAR(law.calcEnergyDensity(d), W, 1e-14 * W) << "m " << m << " d " << d;
    }
  }
  // At d = d0 the pressure is K, whatever m.
  EXPECT_DOUBLE_EQ(powerLaw(K, 2.0).calcPressure(kD0), K);
  EXPECT_DOUBLE_EQ(powerLaw(K, 1.0).calcPressure(kD0), K);
}

TEST(ContactLaw, EnergyDensityIsTheIntegralOfPressure) {
  ContactLaw ef;
  for (const ContactLaw& law : {ef, powerLaw(3e7, 1.0), powerLaw(3e7, 2.0), powerLaw(3e7, 2.5)}) {
    for (double d : {5e-5, 4e-4, 2e-3}) {
      const double W =
          test::integrateGaussLegendre([&](double s) { return law.calcPressure(s); }, 0.0, d);
      EXPECT_NEAR(law.calcEnergyDensity(d), W, 1e-12 * W) << d;
      const double e = 1e-3 * d;
      const double dW = (law.calcEnergyDensity(d + e) - law.calcEnergyDensity(d - e)) / (2 * e);
      EXPECT_NEAR(dW, law.calcPressure(d), 1e-6 * law.calcPressure(d)) << d;
    }
  }
}

TEST(ContactLaw, DefaultsAreValid) {
  EXPECT_NO_THROW(ContactLaw().validate());
}

TEST(ContactLaw, EachBadFieldIsNamed) {
  using test::inputErrorMessage;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    double ContactLaw::*field;
    double value;
    const char* expected;
  };
  const Case cases[] = {
      {&ContactLaw::youngs_modulus, 0.0, "youngs_modulus must be > 0"},
      {&ContactLaw::youngs_modulus, -1e6, "youngs_modulus must be > 0"},
      {&ContactLaw::youngs_modulus, nan, "youngs_modulus must be > 0"},
      {&ContactLaw::youngs_modulus, inf, "youngs_modulus must be > 0 and finite"},
      {&ContactLaw::poissons_ratio, 0.5, "poissons_ratio must be in [0, 0.5)"},
      {&ContactLaw::poissons_ratio, -0.1, "poissons_ratio must be in [0, 0.5)"},
      {&ContactLaw::poissons_ratio, nan, "poissons_ratio must be in [0, 0.5)"},
      {&ContactLaw::thickness, 0.0, "thickness must be > 0"},
      {&ContactLaw::thickness, -5e-3, "thickness must be > 0"},
      {&ContactLaw::power_stiffness, 0.0, "power_stiffness must be > 0"},
      {&ContactLaw::power_stiffness, nan, "power_stiffness must be > 0"},
      {&ContactLaw::power_exponent, 0.5, "power_exponent must be >= 1"},
      {&ContactLaw::power_exponent, inf, "power_exponent must be >= 1 and finite"},
      {&ContactLaw::damping, -1.0, "damping must be >= 0"},
      {&ContactLaw::damping, nan, "damping must be >= 0"},
      {&ContactLaw::friction, -0.04, "friction must be >= 0"},
      {&ContactLaw::slip_velocity, 0.0, "slip_velocity must be > 0"},
      {&ContactLaw::slip_velocity, -1e-3, "slip_velocity must be > 0"},
  };
  for (const Case& c : cases) {
    ContactLaw law;
    law.*(c.field) = c.value;
    const std::string msg = inputErrorMessage([&] { law.validate(); });
    EXPECT_NE(msg.find(std::string("contact law: ") + c.expected), std::string::npos)
        << c.expected << " for " << c.value << ": " << msg;
  }
}

}  // namespace
}  // namespace tkasim
