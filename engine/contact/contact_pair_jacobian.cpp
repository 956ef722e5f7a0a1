#include "engine/contact/contact_pair_jacobian.hpp"

#include <algorithm>
#include <cmath>

#include "engine/common/input_error.hpp"

namespace tkasim {
namespace {
using Row3 = Eigen::Matrix<double, 1, 3>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Map3 = Eigen::Matrix<double, 3, 2 * kBodyPerturbationSize>;  // 3 x 24
using Map6 = Eigen::Matrix<double, 6, 2 * kBodyPerturbationSize>;

Mat3 skew(const Vec3& a) {
  Mat3 s;
  s << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return s;
}

// The law's force f at one point (contact_law.hpp, as in contact_pair.cpp's pass 3) and its
// derivative along three directions, given the directions' derivatives of d, g, A and v.
struct PointLaw {
  double pressure, slope, area, damping, friction, vreg2;
  Vec3 g, v;
};

Mat3 calcForceDerivative(const PointLaw& p, const Row3& dd, const Mat3& dg, const Row3& dA,
                         const Mat3& dv, Vec3* force) {
  const double gv = p.g.dot(p.v);
  const double dampRaw = 1.0 - p.damping * gv;
  const double damp = std::max(dampRaw, 0.0);
  const double fScale = p.pressure * p.area * damp;
  const double g2 = p.g.squaredNorm(), sg = std::sqrt(g2);
  const double fn = fScale * sg;
  const double w = gv / g2;
  const Vec3 t = p.v - w * p.g;
  const double tn2 = t.squaredNorm() + p.vreg2, tn = std::sqrt(tn2);
  const double mu = p.friction * fn / tn;
  if (force) *force = fScale * p.g - mu * t;

  const Row3 dgv = p.g.transpose() * dv + p.v.transpose() * dg;
  const Row3 ddamp = dampRaw > 0.0 ? Row3(-p.damping * dgv) : Row3::Zero();
  const Row3 dfScale =
      p.slope * p.area * damp * dd + p.pressure * damp * dA + p.pressure * p.area * ddamp;
  const Row3 dg2 = 2.0 * p.g.transpose() * dg;
  const Row3 dfn = sg * dfScale + fScale / (2.0 * sg) * dg2;
  const Row3 dw = dgv / g2 - gv / (g2 * g2) * dg2;
  const Mat3 dt = dv - p.g * dw - w * dg;
  const Row3 dtn2 = 2.0 * t.transpose() * dt;
  const Row3 dmu = p.friction * (dfn / tn - fn / (2.0 * tn2 * tn) * dtn2);
  return p.g * dfScale + fScale * dg - t * dmu - mu * dt;
}

double calcEdgeTaperSlope(double delta, double taper) {  // ds(delta / w_t)/d delta [1/m]
  if (taper <= 0.0 || !(delta < taper) || !(delta > 0.0)) return 0.0;
  const double x = delta / taper;
  return 6.0 * x * (1.0 - x) / taper;
}
double calcEdgeTaper(double delta, double taper) {  // as contact_pair.cpp's
  if (taper <= 0.0 || !(delta < taper)) return 1.0;
  const double x = std::max(delta, 0.0) / taper;
  return x * x * (3.0 - 2.0 * x);
}

Map3 select(int column) {  // the 3 x 24 selector of one 3-block of the perturbation
  Map3 m = Map3::Zero();
  m.middleCols<3>(column).setIdentity();
  return m;
}
}  // namespace

ContactPairJacobian calcContactPairJacobian(const PointCloud& cloud, const HeightSurface& surface,
                                            const ContactLaw& law, const BodyMotion& motion_C,
                                            const BodyMotion& motion_B, const CloudBlocks* blocks) {
  TKASIM_DEMAND(cloud.area.size() == cloud.p_B.size());
  TKASIM_DEMAND(!blocks || blocks->point_count == cloud.p_B.size());
  const Pose X_WS = motion_B.X_WB * surface.X_BS();
  const Pose X_SC = X_WS.inverse() * motion_C.X_WB;
  const Mat3& R = X_SC.R;
  const Mat3 absR = R.cwiseAbs();
  const Mat3& R_WS = X_WS.R;
  const Vec3 s = X_WS.p;
  const Vec3 a_W = motion_C.calcPointVelocity(s) - motion_B.calcPointVelocity(s);
  const Vec3 dw_W = motion_C.w_WB - motion_B.w_WB;
  const Vec3 a_S = R_WS.transpose() * a_W, dw_S = R_WS.transpose() * dw_W;
  const Mat3 skewDw = skew(dw_S);
  const double bound = surface.heightBound();
  const double taper = law.edge_taper;
  const ConvexHull& hull = surface.hull();

  // Sums over touching points, in S about S's origin: rows (moment, force), columns
  // (beta, alpha) for A6 and (eps, gam) for B6; and the wrench itself.
  Mat6 A6 = Mat6::Zero(), B6 = Mat6::Zero();
  Vec3 force_S = Vec3::Zero(), moment_S = Vec3::Zero();
  PointLaw pl{0,
              0,
              0,
              law.damping,
              law.friction,
              law.slip_velocity * law.slip_velocity,
              Vec3::Zero(),
              Vec3::Zero()};
  const std::size_t n = cloud.p_B.size();
  for (std::size_t k = 0; k < n; ++k) {
    if (blocks && k % CloudBlocks::kPoints == 0 &&
        isCloudBlockClear(*blocks, k / CloudBlocks::kPoints, X_SC, absR, surface)) {
      k += CloudBlocks::kPoints - 1;
      continue;
    }
    const Vec3 p = X_SC * cloud.p_B[k];
    if (p.y() > bound) continue;
    const double u = p.x(), v = p.z();
    double weight = 1.0, weightSlope = 0.0;
    Vec2 insideGradient = Vec2::Zero();
    const HeightSurface::BoundCell* cell = surface.findBoundCell(u, v);
    if (cell && p.y() > cell->a + cell->b_u * u + cell->b_v * v) continue;
    if (!cell || cell->edge_clearance < taper) {
      const Vec2 q(u, v);
      if ((!cell || !cell->inside_hull) && !hull.contains(q)) continue;
      const double delta = hull.calcInsideDistance(q);
      weight = calcEdgeTaper(delta, taper);
      weightSlope = calcEdgeTaperSlope(delta, taper);
      if (weightSlope != 0.0) {
        const double e = 1e-7;  // [m]: the inside distance is linear between its kinks
        insideGradient =
            Vec2(
                hull.calcInsideDistance(Vec2(u + e, v)) - hull.calcInsideDistance(Vec2(u - e, v)),
                hull.calcInsideDistance(Vec2(u, v + e)) - hull.calcInsideDistance(Vec2(u, v - e))) /
            (2 * e);
      }
    }
    Vec2 grad;
    Vec3 hess;
    const double h = surface.height().calcValueGradientHessian(u, v, grad, hess);
    const double d = h - p.y();
    if (!(d > 0.0)) continue;
    const double area0 = cloud.area[k];
    pl.pressure = law.calcPressure(d);
    pl.slope = law.calcPressureSlope(d);
    pl.area = area0 * weight;
    pl.g = Vec3(-grad.x(), 1.0, -grad.y());
    pl.v = a_S + dw_S.cross(p);
    // Derivatives with respect to p_S = (u, y, v).
    const Row3 dd(grad.x(), -1.0, grad.y());
    Mat3 dg = Mat3::Zero();
    dg(0, 0) = -hess.x();
    dg(2, 0) = -hess.y();
    dg(0, 2) = -hess.y();
    dg(2, 2) = -hess.z();
    const Row3 dA = area0 * weightSlope * Row3(insideGradient.x(), 0.0, insideGradient.y());
    Vec3 f;
    const Mat3 Kp = calcForceDerivative(pl, dd, dg, dA, Mat3::Zero(), &f);
    const Mat3 Kv = calcForceDerivative(pl, Row3::Zero(), Mat3::Zero(), Row3::Zero(),
                                        Mat3::Identity(), nullptr);
    const Mat3 G = Kp + Kv * skewDw;
    const Mat3 P = skew(p);
    // Phi = [-P, I]: dp_S = Phi (beta, alpha); Psi = [P; I] takes a point force to (moment, force).
    Eigen::Matrix<double, 3, 6> GPhi, KvPhi;
    GPhi << -G * P, G;
    KvPhi << -Kv * P, Kv;
    A6.topRows<3>() += P * GPhi;
    A6.bottomRows<3>() += GPhi;
    const Mat3 F = skew(f);  // dp_S x f = -[f]x dp_S
    A6.topLeftCorner<3, 3>() += F * P;
    A6.topRightCorner<3, 3>() -= F;
    B6.topRows<3>() += P * KvPhi;
    B6.bottomRows<3>() += KvPhi;
    force_S += f;
    moment_S += p.cross(f);
  }

  // From the bodies' perturbations to (beta, alpha, eps, gam) in S, and back to W.
  const Map3 thetaC = select(0), pC = select(3), wC = select(6), vC = select(9);
  const Map3 thetaB = select(12), pB = select(15), wB = select(18), vB = select(21);
  const Vec3 rC = s - motion_C.X_WB.p, rB = s - motion_B.X_WB.p;
  const Mat3 SrC = skew(rC), SrB = skew(rB);
  const Map3 ds = -SrB * thetaB + pB;  // S's origin moves with B
  const Map3 dTheta = thetaC - thetaB;
  const Map3 dA_W = pC - SrC * thetaC - pB + SrB * thetaB;  // relative translation at s
  const Map3 da_W = vC - SrC * wC - vB + SrB * wB + skew(motion_C.w_WB) * (ds - pC) +
                    skew(motion_B.w_WB) * SrB * thetaB;
  const Map3 ddw_W = wC - wB;
  const Mat3 R_SW = R_WS.transpose();
  Map6 pose, vel;
  pose << R_SW * dTheta, R_SW * dA_W;
  vel << R_SW * (ddw_W + skew(dw_W) * thetaB), R_SW * (da_W + skew(a_W) * thetaB);
  const Map6 dWrench_S = A6 * pose + B6 * vel;

  const Vec3 force_W = R_WS * force_S, moment_W = R_WS * moment_S;
  const Mat3 Sf = skew(force_W);
  const Map3 dForce = -Sf * thetaB + R_WS * dWrench_S.bottomRows<3>();
  const Map3 dMoment = -skew(moment_W) * thetaB + R_WS * dWrench_S.topRows<3>();
  ContactPairJacobian J;
  J.middleRows<3>(0) = dMoment - Sf * (ds - pC) + SrC * dForce;
  J.middleRows<3>(3) = dForce;
  J.middleRows<3>(6) = -(dMoment - Sf * (ds - pB) + SrB * dForce);
  J.middleRows<3>(9) = -dForce;
  return J;
}

BodyMotion perturbBodyMotion(const BodyMotion& m, const Eigen::Matrix<double, 12, 1>& x) {
  BodyMotion out = m;
  const Vec3 theta = x.segment<3>(0);
  const double angle = theta.norm();
  if (angle > 0) out.X_WB.R = Eigen::AngleAxisd(angle, theta / angle).toRotationMatrix() * m.X_WB.R;
  out.X_WB.p += x.segment<3>(3);
  out.w_WB += x.segment<3>(6);
  out.v_WBo += x.segment<3>(9);
  return out;
}

}  // namespace tkasim
