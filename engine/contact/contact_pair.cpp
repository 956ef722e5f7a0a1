#include "engine/contact/contact_pair.hpp"

#include <algorithm>
#include <cmath>
#include <span>

#include "engine/common/input_error.hpp"

namespace tkasim {
namespace {
// Points are processed in blocks of kBlock:
//   pass 1 skips the culling blocks (cloud_blocks.hpp) that clear the surface, transforms the
//          rest of the block into S and keeps the candidates that may touch (below the global
//          height bound and the grid cell's linear bound, inside the hull);
//   pass 2 evaluates h and its gradient for all candidates in one batch;
//   pass 3 applies the law to the candidates two at a time (SIMD lanes), a candidate with
//          d <= 0 contributing exactly nothing, and sums into two-lane accumulators.
// Summation order depends only on the cloud, never on threads: results are deterministic.
constexpr int kBlock = 64;
static_assert(kBlock % CloudBlocks::kPoints == 0);
using Pair = Eigen::Array2d;

struct Frame {     // the per-call constants of pass 3, in S
  Vec3 a_S, dw_S;  // v_rel(p_S) = a_S + dw_S x p_S [m/s]
  double kEF, damping, friction, vreg2;
};

struct Sums {  // two-lane partial sums of pass 3
  Pair fx = Pair::Zero(), fy = Pair::Zero(), fz = Pair::Zero();
  Pair mx = Pair::Zero(), my = Pair::Zero(), mz = Pair::Zero();
  Pair cx = Pair::Zero(), cy = Pair::Zero(), cz = Pair::Zero();
  Pair normal = Pair::Zero(), area = Pair::Zero(), energy = Pair::Zero();
  Pair maxDepth = Pair::Zero(), count = Pair::Zero();
};

// Area weight s(delta / w_t) of a point at distance delta inside the hull (see contact_law.hpp).
double calcEdgeTaper(double delta, double taper) {
  if (taper <= 0.0 || !(delta < taper)) return 1.0;
  const double x = std::max(delta, 0.0) / taper;
  return x * x * (3.0 - 2.0 * x);
}

// Pass 3 on candidates [0, m) of a block (m even: the caller pads with a non-touching copy).
template <bool kLinearEF>
void accumulateForces(const ContactLaw& law, const Frame& fr, std::size_t m, const double* cu,
                      const double* cv, const double* cy, const double* ca, const double* ch,
                      const double* chu, const double* chv, Sums& S) {
  for (std::size_t r = 0; r < m; r += 2) {
    const Pair u = Eigen::Map<const Pair>(cu + r), v = Eigen::Map<const Pair>(cv + r);
    const Pair y = Eigen::Map<const Pair>(cy + r), A = Eigen::Map<const Pair>(ca + r);
    const Pair h = Eigen::Map<const Pair>(ch + r);
    const Pair gx = -Eigen::Map<const Pair>(chu + r), gz = -Eigen::Map<const Pair>(chv + r);
    const Pair d = (h - y).max(0.0);  // penetration; 0 for a candidate that does not touch
    const Pair touching = ((h - y) > 0.0).cast<double>();
    Pair pressure, energy;
    if constexpr (kLinearEF) {
      pressure = fr.kEF * d;
      energy = 0.5 * fr.kEF * d * d;
    } else {
      pressure = d.unaryExpr([&law](double x) { return law.calcPressure(x); });
      energy = d.unaryExpr([&law](double x) { return law.calcEnergyDensity(x); });
    }
    // v_rel = a_S + dw_S x p_S with p_S = (u, y, v)
    const Pair vx = fr.a_S.x() + (fr.dw_S.y() * v - fr.dw_S.z() * y);
    const Pair vy = fr.a_S.y() + (fr.dw_S.z() * u - fr.dw_S.x() * v);
    const Pair vz = fr.a_S.z() + (fr.dw_S.x() * y - fr.dw_S.y() * u);
    const Pair gv = gx * vx + vy + gz * vz;  // g . v_rel = -d_dot
    const Pair g2 = gx * gx + 1.0 + gz * gz;
    // Normal force p A max(0, 1 + c d_dot) along g, and its magnitude.
    const Pair fScale = pressure * A * (1.0 - fr.damping * gv).max(0.0);
    const Pair fn = fScale * g2.sqrt();
    // Sliding velocity tangent to the surface and the regularised Coulomb coefficient.
    const Pair w = gv / g2;
    const Pair tx = vx - w * gx, ty = vy - w, tz = vz - w * gz;
    const Pair mu = fr.friction * fn / (tx * tx + ty * ty + tz * tz + fr.vreg2).sqrt();
    const Pair fx = fScale * gx - mu * tx, fy = fScale - mu * ty, fz = fScale * gz - mu * tz;
    S.fx += fx;
    S.fy += fy;
    S.fz += fz;
    S.mx += y * fz - v * fy;  // p_S x f
    S.my += v * fx - u * fz;
    S.mz += u * fy - y * fx;
    S.cx += fn * u;  // centre of pressure on the surface: (u, h, v) weighted by |F_n|
    S.cy += fn * h;
    S.cz += fn * v;
    S.normal += fn;
    S.area += A * touching;
    S.energy += A * energy;
    S.maxDepth = S.maxDepth.max(d);
    S.count += touching;
  }
}
}  // namespace

ContactPairResult evaluateContactPair(const PointCloud& cloud, const HeightSurface& surface,
                                      const ContactLaw& law, const BodyMotion& motion_C,
                                      const BodyMotion& motion_B, const CloudBlocks* blocks) {
  TKASIM_DEMAND(cloud.area.size() == cloud.p_B.size());
  TKASIM_DEMAND(!blocks || blocks->point_count == cloud.p_B.size());
  ContactPairResult result;
  const Pose X_WS = motion_B.X_WB * surface.X_BS();
  const Pose X_SW = X_WS.inverse();
  const Pose X_SC = X_SW * motion_C.X_WB;
  const Mat3& R = X_SC.R;
  const Vec3& t = X_SC.p;
  const Mat3 absR = R.cwiseAbs();
  const double bound = surface.heightBound();
  const ConvexHull& hull = surface.hull();
  const double taper = law.edge_taper;

  // Relative velocity of cloud material points w.r.t. surface material points, in S:
  // v_rel(P) = a_S + dw_S x p_S (see the derivation in body_motion.hpp's point velocity).
  const Vec3 p_WS = X_WS.p;
  const Vec3 dw_W = motion_C.w_WB - motion_B.w_WB;
  const Vec3 vC_at_S = motion_C.calcPointVelocity(p_WS);
  const Vec3 vB_at_S = motion_B.calcPointVelocity(p_WS);
  const Frame frame{X_SW.R * (vC_at_S - vB_at_S),
                    X_SW.R * dw_W,
                    law.calcFoundationStiffness(),
                    law.damping,
                    law.friction,
                    law.slip_velocity * law.slip_velocity};
  const bool linearEF = law.kind == ContactLawKind::ElasticFoundation;
  Sums sums;

  // Candidates of one block; one spare slot for padding to an even count.
  double cu[kBlock + 1], cv[kBlock + 1], cy[kBlock + 1], ca[kBlock + 1];
  double ch[kBlock + 1], chu[kBlock + 1], chv[kBlock + 1];
  const std::size_t n = cloud.p_B.size();
  for (std::size_t base = 0; base < n; base += kBlock) {
    const std::size_t end = std::min(n, base + kBlock);
    // Pass 1: transform and reject.
    std::size_t m = 0;
    for (std::size_t k = base; k < end; ++k) {
      if (blocks && k % CloudBlocks::kPoints == 0 &&
          isCloudBlockClear(*blocks, k / CloudBlocks::kPoints, X_SC, absR, surface)) {
        k += CloudBlocks::kPoints - 1;  // the whole culling block is clear of the surface
        continue;
      }
      const Vec3& pC = cloud.p_B[k];
      const double y = R(1, 0) * pC.x() + R(1, 1) * pC.y() + R(1, 2) * pC.z() + t.y();
      if (y > bound) continue;  // above the highest point of the surface
      const double u = R(0, 0) * pC.x() + R(0, 1) * pC.y() + R(0, 2) * pC.z() + t.x();
      const double v = R(2, 0) * pC.x() + R(2, 1) * pC.y() + R(2, 2) * pC.z() + t.z();
      double weight = 1.0;  // hull-edge taper of the point's area
      const HeightSurface::BoundCell* cell = surface.findBoundCell(u, v);
      if (cell && y > cell->a + cell->b_u * u + cell->b_v * v) continue;  // above h in this cell
      if (!cell && surface.isBeyondHull(u, v)) continue;  // hull.contains would be false
      if (!cell || cell->edge_clearance < taper) {
        const Vec2 p(u, v);
        if ((!cell || !cell->inside_hull) && !hull.contains(p)) continue;
        weight = calcEdgeTaper(hull.calcInsideDistance(p), taper);
      }
      cu[m] = u;
      cv[m] = v;
      cy[m] = y;
      ca[m] = cloud.area[k] * weight;
      ++m;
    }
    if (m == 0) continue;
    // Pass 2: heights and gradients of the candidates.
    surface.height().calcValuesAndGradients(
        std::span<const double>(cu, m), std::span<const double>(cv, m), std::span<double>(ch, m),
        std::span<double>(chu, m), std::span<double>(chv, m));
    // Pass 3: an odd count is padded with a copy of the last candidate moved 1 m above the
    // surface, which contributes exactly zero.
    if (m % 2 == 1) {
      cu[m] = cu[m - 1];
      cv[m] = cv[m - 1];
      ca[m] = ca[m - 1];
      ch[m] = ch[m - 1];
      chu[m] = chu[m - 1];
      chv[m] = chv[m - 1];
      cy[m] = ch[m - 1] + 1.0;
      ++m;
    }
    if (linearEF) {
      accumulateForces<true>(law, frame, m, cu, cv, cy, ca, ch, chu, chv, sums);
    } else {
      accumulateForces<false>(law, frame, m, cu, cv, cy, ca, ch, chu, chv, sums);
    }
  }

  ContactSummary& sum = result.summary;
  const Vec3 force_S(sums.fx.sum(), sums.fy.sum(), sums.fz.sum());
  const Vec3 moment_S(sums.mx.sum(), sums.my.sum(), sums.mz.sum());  // about S's origin, in S
  const Vec3 copSum(sums.cx.sum(), sums.cy.sum(), sums.cz.sum());
  sum.normal_force = sums.normal.sum();
  sum.area = sums.area.sum();
  sum.max_penetration = sums.maxDepth.maxCoeff();
  sum.elastic_energy = sums.energy.sum();
  sum.points_in_contact = static_cast<int>(sums.count.sum());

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
