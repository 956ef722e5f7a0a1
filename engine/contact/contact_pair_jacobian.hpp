// Analytic derivatives of one contact pair's wrenches (contact_pair.hpp) with respect to the
// motions of its two bodies, for the implicit integrator's Jacobian and the quasi-static Newton.
//
// Body motion perturbation (per body, 12 numbers, all in W):
//   x = (dtheta, dp, dw, dv):  R_WB -> (I + [dtheta]x) R_WB,  p_WBo -> p_WBo + dp,
//                              w_WB -> w_WB + dw,             v_WBo -> v_WBo + dv.
// Output rows (12): (torque, force) on the cloud's body C, then on the surface's body B, about
// each body's origin, in W (BodyWrench's order). Columns (24): x of C, then x of B.
//
// Per touching point (d > 0) in the surface frame S, the force f_S(p_S, v_S) of contact_law.hpp
// depends on the point p_S = (u, y, v) (through d = h - y, g = (-h_u, 1, -h_v) with the
// Hessian of h, and the hull-edge taper of the area) and on the relative velocity v_S; its
// 3x3 derivatives K_p = df/dp_S and K_v = df/dv_S follow the chain of the law (damping
// max(0, 1 - c g.v), the regularised friction -mu |F_n| t / sqrt(|t|^2 + v_reg^2)). The
// relative motion enters as a rigid field: with (beta, alpha) the relative rotation and the
// relative translation at S's origin, and (eps, gam) the same for the velocity field,
//   dp_S = alpha - p_S x beta,   dv_S = gam - p_S x eps + dw_S x dp_S,
// so per point df = G Phi (beta, alpha) + K_v Phi (eps, gam), G = K_p + K_v [dw_S]x,
// Phi = [-[p_S]x, I]; the moment about S's origin adds dp_S x f. The sums over points are two
// 6x6 blocks; the map from body perturbations to (beta, alpha, eps, gam) and from S back to the
// bodies' origins in W (frame rotation by dtheta_B, moving origins) is exact and done once.
// Not differentiated: points entering or leaving contact (d = 0, where f is continuous for
// these laws), the damping clamp's kink and the hull boundary; the taper's inside distance is
// piecewise linear and differentiated by central differences of it (exact off its kinks).
#pragma once

#include <Eigen/Core>

#include "engine/common/body_motion.hpp"
#include "engine/contact/cloud_blocks.hpp"
#include "engine/contact/contact_law.hpp"
#include "engine/geometry/height_surface.hpp"
#include "engine/geometry/point_cloud.hpp"

namespace tkasim {

inline constexpr int kBodyPerturbationSize = 12;  // (dtheta, dp, dw, dv), see above

// d(torque_C, force_C, torque_B, force_B) / d(x_C, x_B).
using ContactPairJacobian = Eigen::Matrix<double, 12, 2 * kBodyPerturbationSize>;

// The derivative of evaluateContactPair's two wrenches at these motions (same arguments).
ContactPairJacobian calcContactPairJacobian(const PointCloud& cloud, const HeightSurface& surface,
                                            const ContactLaw& law, const BodyMotion& motion_C,
                                            const BodyMotion& motion_B,
                                            const CloudBlocks* blocks = nullptr);

// The motion perturbed by x (first order as above, with the rotation applied exactly as
// exp([dtheta]x) so that R stays orthonormal): for finite-difference checks.
BodyMotion perturbBodyMotion(const BodyMotion& motion, const Eigen::Matrix<double, 12, 1>& x);

}  // namespace tkasim
