// Contact force law of one pair, per cloud point of area A [m^2] at penetration d [m] (d > 0):
//   elastic foundation:  p(d) = E (1 - nu) / ((1 + nu)(1 - 2 nu)) * d / t      [Pa]
//   power-law penalty:   p(d) = K * (d / 1 mm)^m                               [Pa]
// Normal force (Hunt-Crossley damping, never pulling):
//   F_n = p(d) * A * max(0, 1 + c * d_dot) * g,   g = (-dh/du, 1, -dh/dv)
// which is along the surface normal n = g/|g|; with c = 0 it is exactly -grad of the potential
//   U = A * integral_0^d p(s) ds   (EF: A k d^2 / 2; power law: A K d0 (d/d0)^(m+1) / (m+1)).
// Friction (regularised Coulomb): F_t = -mu |F_n| v_t / sqrt(|v_t|^2 + v_reg^2), v_t the sliding
// velocity tangent to the surface [m/s].
#pragma once

namespace tkasim {

enum class ContactLawKind { ElasticFoundation, PowerLaw };

struct ContactLaw {
  ContactLawKind kind = ContactLawKind::ElasticFoundation;
  double youngs_modulus = 46.3e6;  // E of the polyethylene [Pa] (dm.osim)
  double poissons_ratio = 0.46;    // nu [-], 0 <= nu < 0.5
  double thickness = 5e-3;         // layer thickness t [m]
  double power_stiffness = 1e6;    // K: pressure at 1 mm penetration [Pa] (power law)
  double power_exponent = 1.0;     // m [-] (power law), 1 or 2 in the original model
  double damping = 20.0;           // Hunt-Crossley c [s/m]
  double friction = 0.04;          // mu [-], CoCr on UHMWPE 0.04-0.1
  double slip_velocity = 1e-3;     // v_reg [m/s], regularisation of friction near zero sliding

  // Pressure p(d) [Pa] for d > 0, and the energy density integral_0^d p(s) ds [J/m^2].
  double calcPressure(double d) const;
  double calcEnergyDensity(double d) const;
  // Elastic-foundation modulus E(1-nu)/((1+nu)(1-2nu)) / t [Pa/m].
  double calcFoundationStiffness() const;
  // Throws InputError naming the bad field.
  void validate() const;
};

}  // namespace tkasim
