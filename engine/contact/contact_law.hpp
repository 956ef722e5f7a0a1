// Contact force law of one pair, per cloud point of area A [m^2] at penetration d [m] (d > 0):
//   elastic foundation:  p(d) = E (1 - nu) / ((1 + nu)(1 - 2 nu)) * d / t      [Pa]
//   power-law penalty:   p(d) = K * (d / 1 mm)^m                               [Pa]
// Normal force (Hunt-Crossley damping, never pulling):
//   F_n = p(d) * A * max(0, 1 + c * d_dot) * g,   g = (-dh/du, 1, -dh/dv)
// which is along the surface normal n = g/|g|; with c = 0 it is exactly -grad of the potential
//   U = A * integral_0^d p(s) ds   (EF: A k d^2 / 2; power law: A K d0 (d/d0)^(m+1) / (m+1)).
// Friction (regularised Coulomb): F_t = -mu |F_n| v_t / sqrt(|v_t|^2 + v_reg^2), v_t the sliding
// velocity tangent to the surface [m/s].
// Hull-edge taper: a point at distance delta inside the surface's hull counts with the area
//   A_eff = A s(delta / w_t),   s(x) = 3x^2 - 2x^3 on [0, 1], 1 beyond,
// so that force is continuous as a penetrating point crosses the hull edge (w_t = 0: a step).
// Within the taper band the force is not a gradient (the weight depends on position).
#pragma once

#include <cmath>

namespace tkasim {

enum class ContactLawKind { ElasticFoundation, PowerLaw };

// The default values are those of a model's contact pair, in SI (ContactPairParams in
// engine/model/model_params.hpp, which `tkasim defaults` prints, is their source; a test keeps
// the two equal). A model sets every field from its pair's parameters.
struct ContactLaw {
  ContactLawKind kind = ContactLawKind::ElasticFoundation;
  double youngs_modulus = 46.3e6;  // E of the polyethylene [Pa] (dm.osim)
  double poissons_ratio = 0.46;    // nu [-], 0 <= nu < 0.5
  double thickness = 5e-3;         // layer thickness t [m]
  double power_stiffness = 10e6;   // K: pressure at 1 mm penetration [Pa] (power law)
  double power_exponent = 1.0;     // m [-] (power law), 1 or 2 in the original model
  double damping = 20.0;           // Hunt-Crossley c [s/m]
  double friction = 0.04;          // mu [-], CoCr on UHMWPE 0.04-0.1
  double slip_velocity = 5e-3;     // v_reg [m/s], regularisation of friction near zero sliding
  double edge_taper = 0.5e-3;      // w_t [m]: width of the area taper inside the hull edge

  static constexpr double kPowerLawReferenceDepth = 1e-3;  // d0 of the power law [m]

  // Pressure p(d) [Pa] for d > 0, and the energy density integral_0^d p(s) ds [J/m^2]. Inline
  // for the contact hot path; the exponents of the original model (m = 1, 2) avoid std::pow.
  double calcPressure(double d) const {
    if (kind == ContactLawKind::ElasticFoundation) return calcFoundationStiffness() * d;
    const double x = d / kPowerLawReferenceDepth;
    if (power_exponent == 1.0) return power_stiffness * x;
    if (power_exponent == 2.0) return power_stiffness * (x * x);
    return power_stiffness * std::pow(x, power_exponent);
  }
  // dp/dd [Pa/m] for d > 0 (the analytic contact Jacobian, contact_pair_jacobian.hpp).
  double calcPressureSlope(double d) const {
    if (kind == ContactLawKind::ElasticFoundation) return calcFoundationStiffness();
    const double x = d / kPowerLawReferenceDepth;
    const double scale = power_stiffness / kPowerLawReferenceDepth;
    if (power_exponent == 1.0) return scale;
    if (power_exponent == 2.0) return scale * 2.0 * x;
    return scale * power_exponent * std::pow(x, power_exponent - 1.0);
  }
  double calcEnergyDensity(double d) const {
    if (kind == ContactLawKind::ElasticFoundation) return 0.5 * calcFoundationStiffness() * d * d;
    const double x = d / kPowerLawReferenceDepth;
    const double scale = power_stiffness * kPowerLawReferenceDepth;
    if (power_exponent == 1.0) return scale * (x * x) / 2.0;
    if (power_exponent == 2.0) return scale * (x * x * x) / 3.0;
    return scale * std::pow(x, power_exponent + 1.0) / (power_exponent + 1.0);
  }
  // Elastic-foundation modulus E(1-nu)/((1+nu)(1-2nu)) / t [Pa/m].
  double calcFoundationStiffness() const {
    const double nu = poissons_ratio;
    return youngs_modulus * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu)) / thickness;
  }
  // Throws InputError naming the bad field.
  void validate() const;
};

}  // namespace tkasim
