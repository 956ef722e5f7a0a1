#include "engine/contact/contact_pair.hpp"

#include <cmath>

namespace tkasim {

ContactPairResult evaluateContactPair(const PointCloud& cloud, const HeightSurface& surface,
                                      const ContactLaw& law, const BodyMotion& motion_C,
                                      const BodyMotion& motion_B) {
  ContactPairResult result;
  const Pose X_WS = motion_B.X_WB * surface.X_BS();
  const Pose X_SW = X_WS.inverse();
  const Pose X_SC = X_SW * motion_C.X_WB;
  const Mat3& R = X_SC.R;
  const Vec3& t = X_SC.p;
  const double bound = surface.heightBound();

  // Relative velocity of cloud material points w.r.t. surface material points, in S:
  // v_rel(P) = a_S + dw_S x p_S (see the derivation in body_motion.hpp's point velocity).
  const Vec3 p_WS = X_WS.p;
  const Vec3 dw_W = motion_C.w_WB - motion_B.w_WB;
  const Vec3 vC_at_S = motion_C.calcPointVelocity(p_WS);
  const Vec3 vB_at_S = motion_B.calcPointVelocity(p_WS);
  const Vec3 a_S = X_SW.R * (vC_at_S - vB_at_S);
  const Vec3 dw_S = X_SW.R * dw_W;

  Vec3 force_S = Vec3::Zero(), moment_S = Vec3::Zero(), copSum = Vec3::Zero();
  ContactSummary& sum = result.summary;
  const double vreg2 = law.slip_velocity * law.slip_velocity;
  const bool linearEF = law.kind == ContactLawKind::ElasticFoundation;
  const double kEF = law.calcFoundationStiffness();
  const std::size_t n = cloud.p_B.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3& pC = cloud.p_B[k];
    const double y = R(1, 0) * pC.x() + R(1, 1) * pC.y() + R(1, 2) * pC.z() + t.y();
    if (y > bound) continue;  // above the highest point of the surface
    const double u = R(0, 0) * pC.x() + R(0, 1) * pC.y() + R(0, 2) * pC.z() + t.x();
    const double v = R(2, 0) * pC.x() + R(2, 1) * pC.y() + R(2, 2) * pC.z() + t.z();
    if (!surface.hull().contains(Vec2(u, v))) continue;
    Vec3 g;
    const double h = surface.calcHeightAndGradientNormal(u, v, g);
    const double d = h - y;
    if (d <= 0) continue;

    const double A = cloud.area[k];
    const double pressure = linearEF ? kEF * d : law.calcPressure(d);
    const Vec3 p_S(u, y, v);
    const Vec3 vrel = a_S + dw_S.cross(p_S);
    const double ddot = -g.dot(vrel);
    const double fScale = pressure * A * std::max(0.0, 1.0 + law.damping * ddot);
    Vec3 f = fScale * g;
    const double g2 = g.squaredNorm();
    const double fn = fScale * std::sqrt(g2);
    if (law.friction > 0 && fn > 0) {
      const Vec3 vt = vrel - (vrel.dot(g) / g2) * g;
      f -= (law.friction * fn / std::sqrt(vt.squaredNorm() + vreg2)) * vt;
    }
    force_S += f;
    moment_S += p_S.cross(f);
    copSum += fn * Vec3(u, h, v);
    sum.normal_force += fn;
    sum.area += A;
    sum.max_penetration = std::max(sum.max_penetration, d);
    sum.elastic_energy += A * (linearEF ? 0.5 * kEF * d * d : law.calcEnergyDensity(d));
    ++sum.points_in_contact;
  }

  // Resultants in W: +F on the cloud's body, -F on the surface's body, torques about origins.
  const Vec3 force_W = X_WS.R * force_S;
  const Vec3 moment_about_S_W = X_WS.R * moment_S;  // sum p_S x f, about S's origin, in W
  result.on_cloud_body.force_W = force_W;
  result.on_cloud_body.torque_W = moment_about_S_W + (p_WS - motion_C.X_WB.p).cross(force_W);
  result.on_surface_body.force_W = -force_W;
  result.on_surface_body.torque_W = -(moment_about_S_W + (p_WS - motion_B.X_WB.p).cross(force_W));
  sum.force_W = force_W;
  sum.force_S = force_S;
  if (sum.normal_force > 0) sum.cop_S = copSum / sum.normal_force;
  return result;
}

}  // namespace tkasim
