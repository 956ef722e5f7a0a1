#include "engine/sim/initial_pose.hpp"

#include <Eigen/Dense>
#include <cmath>

#include "engine/common/units.hpp"

namespace tkasim {
namespace {

const ContactPairModel* findPair(const KneeModel& m, const std::string& surface) {
  for (const auto& p : m.contact_pairs)
    if (p.surface->name() == surface) return &p;
  return nullptr;
}

void setFreeBody(Eigen::VectorXd& y, int offset, const Pose& X_WB, const RigidBodyInertia& body) {
  const Vec3 com = X_WB * body.com_B;
  const Eigen::Quaterniond q(X_WB.R);
  y.segment<3>(offset) = com;
  y(offset + 3) = q.w();
  y(offset + 4) = q.x();
  y(offset + 5) = q.y();
  y(offset + 6) = q.z();
  y.segment<6>(offset + 7).setZero();
}

}  // namespace

double calcCloudGap(const PointCloud& cloud, const HeightSurface& surface, const Pose& X_WC,
                    const Pose& X_WB) {
  const Pose X_SC = (X_WB * surface.X_BS()).inverse() * X_WC;
  double gap = INFINITY;
  for (const Vec3& p : cloud.p_B) {
    const Vec3 s = X_SC * p;
    if (!surface.hull().contains(Vec2(s.x(), s.z()))) continue;
    gap = std::min(gap, s.y() - surface.calcHeight(s.x(), s.z()));
  }
  return gap;
}

InitialPose findInitialPose(KneeSystem& system) {
  const KneeModel& m = system.model();
  const Activity& activity = system.activity();
  const double t0 = activity.startTime();
  const BodyMotion tibia = activity.calcTibiaMotion(t0);
  const double flexion0 = activity.calcTarget(t0).angle;
  InitialPose out;
  out.y = Eigen::VectorXd::Zero(kStateSize);

  // Femur: flexed by flexion0 about T's z, over the dwell points; Newton on (height, adduction).
  const ContactPairModel* med = findPair(m, "insert.medial_plateau");
  const ContactPairModel* lat = findPair(m, "insert.lateral_plateau");
  Vec3 dwell_T = Vec3::Zero();
  if (med && lat) dwell_T = 0.5 * (med->surface->X_BS().p + lat->surface->X_BS().p);
  double height = 0.002, adduction = 0;
  auto femurPose = [&](double h, double a) {
    return tibia.X_WB * Pose{rotZ(flexion0) * rotX(a), Vec3(dwell_T.x(), dwell_T.y() + h, dwell_T.z())};
  };
  auto gaps = [&](double h, double a) {
    const Pose X_WF = femurPose(h, a);
    return Vec2(calcCloudGap(*med->cloud, *med->surface, X_WF, tibia.X_WB),
                calcCloudGap(*lat->cloud, *lat->surface, X_WF, tibia.X_WB));
  };
  if (med && lat) {
    for (int it = 0; it < 30; ++it) {
      const Vec2 g = gaps(height, adduction);
      if (!g.allFinite()) break;
      if (g.cwiseAbs().maxCoeff() < 1e-6) break;
      const double dh = 1e-5, da = 1e-4;
      Eigen::Matrix2d J;
      J.col(0) = (gaps(height + dh, adduction) - g) / dh;
      J.col(1) = (gaps(height, adduction + da) - g) / da;
      const Vec2 step = J.fullPivLu().solve(-g);
      if (!step.allFinite()) break;
      height += std::clamp(step.x(), -0.005, 0.005);
      adduction += std::clamp(step.y(), -0.05, 0.05);
    }
    const Vec2 g = gaps(height, adduction);
    out.medial_gap_m = g.x();
    out.lateral_gap_m = g.y();
  }
  const Pose X_WF = femurPose(height, adduction);
  setFreeBody(out.y, kFemurState, X_WF, m.femur);

  // Patella: dome apex on the groove bottom at a trochlear angle that follows flexion, its axis
  // along the groove normal; then moved along that normal until it just touches.
  const ContactPairModel* pf = findPair(m, "femur.trochlea");
  const TrochleaParams& tr = m.params.design.trochlea;
  const double alpha = (10 + 0.6 * units::radToDeg(flexion0)) * units::kDeg;
  const Vec3 normal_F(std::cos(alpha), -std::sin(alpha), 0);
  const Vec3 bottom_F = Vec3(tr.centre_ap_mm, tr.centre_height_mm, 0) * units::kMm + tr.groove_radius_mm * units::kMm * normal_F;
  const Mat3 R_FP = rotZ(-alpha);
  const Vec3 apex_P(-m.params.design.patella.dome_height_mm * units::kMm, 0, 0);
  double offset = 0.002;
  auto patellaPose = [&](double o) { return X_WF * Pose{R_FP, bottom_F + o * normal_F - R_FP * apex_P}; };
  if (pf) {
    for (int it = 0; it < 30; ++it) {
      const double g = calcCloudGap(*pf->cloud, *pf->surface, patellaPose(offset), X_WF);
      if (!std::isfinite(g) || std::abs(g) < 1e-6) break;
      const double g2 = calcCloudGap(*pf->cloud, *pf->surface, patellaPose(offset + 1e-5), X_WF);
      const double slope = (g2 - g) / 1e-5;
      if (!(std::abs(slope) > 1e-3)) break;
      offset -= std::clamp(g / slope, -0.005, 0.005);
    }
    out.patella_gap_m = calcCloudGap(*pf->cloud, *pf->surface, patellaPose(offset), X_WF);
  }
  setFreeBody(out.y, kPatellaState, patellaPose(offset), m.patella);

  // Ligament rest lengths from the reference strains at this pose.
  std::vector<double> lengths = system.calcBundleLengths(t0, out.y.data());
  std::size_t k = 0;
  for (const LigamentModel& lig : m.ligaments)
    for (std::size_t b = 0; b < lig.bundles.size(); ++b, ++k) lengths[k] /= (1 + lig.reference_strain);
  system.setRestLengths(lengths);
  system.setHipRestZ((X_WF * m.hip_F).z());

  // Controller: static estimate of the quadriceps force, the moment of the weight about the
  // knee over a 40 mm patellar-tendon lever arm.
  const Vec3 com_W = X_WF * m.femur.com_B;
  const double lever = std::max(0.0, X_WF.p.x() - com_W.x());  // hip behind the knee: flexing
  out.y(kControlState) = std::min(m.quad_max_force, m.femur.mass * units::kGravity * lever / 0.04);
  out.y(kControlState + 1) = 0;
  out.y(kControlState + 2) = m.params.controller.vm_share_initial;
  return out;
}

}  // namespace tkasim
