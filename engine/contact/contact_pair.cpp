#include "engine/contact/contact_pair.hpp"

#include <algorithm>
#include <cmath>
#include <span>

#include "engine/common/input_error.hpp"

namespace tkasim {
namespace {
// Points are processed in blocks: pass 1 transforms a block and rejects the points that cannot
// touch (global height bound, the grid cell's linear bound, the hull); pass 2 evaluates h and
// its gradient for the remaining candidates in one vectorisable batch; pass 3 applies the law.
constexpr int kBlock = 64;
}  // namespace

ContactPairResult evaluateContactPair(const PointCloud& cloud, const HeightSurface& surface,
                                      const ContactLaw& law, const BodyMotion& motion_C,
                                      const BodyMotion& motion_B) {
  TKASIM_DEMAND(cloud.area.size() == cloud.p_B.size());
  ContactPairResult result;
  const Pose X_WS = motion_B.X_WB * surface.X_BS();
  const Pose X_SW = X_WS.inverse();
  const Pose X_SC = X_SW * motion_C.X_WB;
  const Mat3& R = X_SC.R;
  const Vec3& t = X_SC.p;
  const double bound = surface.heightBound();
  const ConvexHull& hull = surface.hull();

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

  const double damping = law.damping, friction = law.friction;
  double normalForce = 0.0, contactArea = 0.0, maxPenetration = 0.0, elasticEnergy = 0.0;
  int pointsInContact = 0;

  // Per block: candidates c*[q], q < m, and penetrating points p*[r], r < c.
  double cu[kBlock], cv[kBlock], cy[kBlock], ca[kBlock], ch[kBlock], chu[kBlock], chv[kBlock];
  double pd[kBlock], pu[kBlock], pv[kBlock], py[kBlock], ph[kBlock], pgx[kBlock], pgz[kBlock],
      pa[kBlock];
  double pressure[kBlock], energy[kBlock], fnormal[kBlock], fx[kBlock], fy[kBlock], fz[kBlock];
  for (std::size_t base = 0; base < n; base += kBlock) {
    const std::size_t end = std::min(n, base + kBlock);
    // Pass 1: transform and reject.
    std::size_t m = 0;
    for (std::size_t k = base; k < end; ++k) {
      const Vec3& pC = cloud.p_B[k];
      const double y = R(1, 0) * pC.x() + R(1, 1) * pC.y() + R(1, 2) * pC.z() + t.y();
      if (y > bound) continue;  // above the highest point of the surface
      const double u = R(0, 0) * pC.x() + R(0, 1) * pC.y() + R(0, 2) * pC.z() + t.x();
      const double v = R(2, 0) * pC.x() + R(2, 1) * pC.y() + R(2, 2) * pC.z() + t.z();
      if (const HeightSurface::BoundCell* cell = surface.findBoundCell(u, v)) {
        if (y > cell->a + cell->b_u * u + cell->b_v * v) continue;  // above h in this cell
        if (!cell->inside_hull && !hull.contains(Vec2(u, v))) continue;
      } else if (!hull.contains(Vec2(u, v))) {
        continue;
      }
      cu[m] = u;
      cv[m] = v;
      cy[m] = y;
      ca[m] = cloud.area[k];
      ++m;
    }
    if (m == 0) continue;
    // Pass 2: heights and gradients of the candidates.
    surface.height().calcValuesAndGradients(
        std::span<const double>(cu, m), std::span<const double>(cv, m), std::span<double>(ch, m),
        std::span<double>(chu, m), std::span<double>(chv, m));
    // Pass 3: the force law. The penetrating points are packed into contiguous arrays so that
    // the loops below are branch-free and vectorise (square roots and divisions included).
    std::size_t c = 0;
    for (std::size_t q = 0; q < m; ++q) {
      const double d = ch[q] - cy[q];
      if (d <= 0) continue;
      pd[c] = d;
      pu[c] = cu[q];
      pv[c] = cv[q];
      py[c] = cy[q];
      ph[c] = ch[q];
      pgx[c] = -chu[q];
      pgz[c] = -chv[q];
      pa[c] = ca[q];
      ++c;
    }
    if (c == 0) continue;
    if (linearEF) {
      for (std::size_t r = 0; r < c; ++r) pressure[r] = kEF * pd[r];
      for (std::size_t r = 0; r < c; ++r) energy[r] = 0.5 * kEF * pd[r] * pd[r];
    } else {
      for (std::size_t r = 0; r < c; ++r) pressure[r] = law.calcPressure(pd[r]);
      for (std::size_t r = 0; r < c; ++r) energy[r] = law.calcEnergyDensity(pd[r]);
    }
    for (std::size_t r = 0; r < c; ++r) {
      const double gx = pgx[r], gz = pgz[r];
      // v_rel = a_S + dw_S x p_S
      const double vx = a_S.x() + (dw_S.y() * pv[r] - dw_S.z() * py[r]);
      const double vy = a_S.y() + (dw_S.z() * pu[r] - dw_S.x() * pv[r]);
      const double vz = a_S.z() + (dw_S.x() * py[r] - dw_S.y() * pu[r]);
      const double gv = gx * vx + vy + gz * vz;  // g . v_rel = -d_dot
      const double g2 = gx * gx + 1.0 + gz * gz;
      const double fScale = pressure[r] * pa[r] * std::max(0.0, 1.0 - damping * gv);
      const double fn = fScale * std::sqrt(g2);
      // Sliding velocity tangent to the surface and the regularised Coulomb coefficient.
      const double w = gv / g2;
      const double tx = vx - w * gx, ty = vy - w, tz = vz - w * gz;
      const double mu = friction * fn / std::sqrt(tx * tx + ty * ty + tz * tz + vreg2);
      fnormal[r] = fn;
      fx[r] = fScale * gx - mu * tx;
      fy[r] = fScale - mu * ty;
      fz[r] = fScale * gz - mu * tz;
    }
    for (std::size_t r = 0; r < c; ++r) {
      const Vec3 f(fx[r], fy[r], fz[r]);
      const Vec3 p_S(pu[r], py[r], pv[r]);
      force_S += f;
      moment_S += p_S.cross(f);
      copSum += fnormal[r] * Vec3(pu[r], ph[r], pv[r]);
      normalForce += fnormal[r];
      contactArea += pa[r];
      maxPenetration = std::max(maxPenetration, pd[r]);
      elasticEnergy += pa[r] * energy[r];
    }
    pointsInContact += static_cast<int>(c);
  }
  sum.normal_force = normalForce;
  sum.area = contactArea;
  sum.max_penetration = maxPenetration;
  sum.elastic_energy = elasticEnergy;
  sum.points_in_contact = pointsInContact;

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
