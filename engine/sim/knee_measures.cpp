#include "engine/sim/knee_measures.hpp"

#include <Eigen/Dense>
#include <cmath>

#include "engine/common/input_error.hpp"
#include "engine/common/units.hpp"
#include "engine/sim/output_channels.hpp"

namespace tkasim {
namespace {
using units::kDeg;
constexpr double kToMm = 1e3;
constexpr double kToDeg = 1 / kDeg;
}  // namespace

KneeMeasures::KneeMeasures(const KneeModel& model) : model_(model) {}

Vec3 KneeMeasures::calcLowestPoint_T(const KneeData& s, int side) const {
  const PointCloud& condyle = side == 0 ? *model_.medial_condyle : *model_.lateral_condyle;
  return condyle.calcLowestPoint_A(s.tibia.X_WB.inverse() * s.femur.X_WB);
}

void KneeMeasures::record(const KneeData& s) {
  if (channels_.empty())
    for (ChannelInfo& c : listOutputChannels(model_))
      channels_.push_back({std::move(c.name), std::move(c.unit), std::move(c.description), {}});
  std::size_t i = 0;
  auto put = [&](double v) { channels_[i++].values.push_back(v); };
  const double bw = model_.body_weight;
  put(s.t);
  put(s.knee.flexion * kToDeg);
  put(s.control.target.angle * kToDeg);
  const Vec3 lowM = calcLowestPoint_T(s, 0), lowL = calcLowestPoint_T(s, 1);
  put(lowM.x() * kToMm);
  put(lowL.x() * kToMm);
  put(lowM.y() * kToMm);
  put(lowL.y() * kToMm);
  const JointAngles fi = decomposeJCS(s.insert.X_WB.R.transpose() * s.femur.X_WB.R);
  const JointAngles it = decomposeJCS(s.tibia.X_WB.R.transpose() * s.insert.X_WB.R);
  put(-s.knee.axial * kToDeg);
  put(-it.axial * kToDeg);
  put(-fi.axial * kToDeg);
  put(-s.knee.adduction * kToDeg);
  const Mat3 R_TF = s.tibia.X_WB.R.transpose() * s.femur.X_WB.R;
  const JointTranslations jt =
      calcJCSTranslations(R_TF, s.tibia.X_WB.R.transpose() * (s.femur.X_WB.p - s.tibia.X_WB.p));
  put(jt.ml * kToMm);
  put(jt.ap * kToMm);
  put(jt.si * kToMm);

  Vec3 vMed = Vec3::Zero(), vLat = Vec3::Zero();
  double fMed = 0, fLat = 0, fPf = 0, fCamP = 0, fCamA = 0, camPy = NAN, camAy = NAN;
  for (std::size_t k = 0; k < model_.contact_pairs.size(); ++k) {
    const ContactSummary& c = s.contacts[k].summary;
    const double f = c.force_W.norm();
    switch (model_.contact_pairs[k].role) {
      case ContactRole::MedialTibiofemoral:
        fMed = f;
        vMed = c.force_W;
        break;
      case ContactRole::LateralTibiofemoral:
        fLat = f;
        vLat = c.force_W;
        break;
      case ContactRole::Patellofemoral:
        fPf = f;
        break;
      case ContactRole::PosteriorCam:
        fCamP = f;
        if (c.points_in_contact) camPy = c.cop_S.x() * kToMm;
        break;
      case ContactRole::AnteriorCam:
        fCamA = f;
        if (c.points_in_contact) camAy = c.cop_S.x() * kToMm;
        break;
      case ContactRole::Other:
        break;
    }
  }
  put(fMed);
  put(fLat);
  put((vMed + vLat).norm());
  put(fPf);
  put(fCamP);
  put(fCamA);
  put(camPy);
  put(camAy);
  for (std::size_t k = 0; k < model_.contact_pairs.size(); ++k) {
    const ContactSummary& c = s.contacts[k].summary;
    const bool on = c.points_in_contact > 0;
    put(c.force_W.norm());
    put(on ? c.cop_S.x() * kToMm : NAN);
    put(on ? c.cop_S.y() * kToMm : NAN);
    put(on ? c.cop_S.z() * kToMm : NAN);
    put(c.area * 1e6);
    put(c.max_penetration * kToMm);
    put(c.points_in_contact);
  }
  std::size_t b = 0;
  double ptForce = 0;
  for (const LigamentModel& lig : model_.ligaments) {
    double sum = 0;
    const std::size_t first = b;
    for (std::size_t k = 0; k < lig.bundles.size(); ++k) sum += s.bundle_force[first + k];
    put(sum);
    for (std::size_t k = 0; k < lig.bundles.size(); ++k, ++b) put(s.bundle_force[b]);
    if (lig.name == "PT") ptForce = sum;
  }
  put(s.drive.quadriceps_force);
  put(s.quadriceps.vm);
  put(s.quadriceps.vl);
  put(s.quadriceps.rf_vi);
  put(s.drive.vm_share);
  put(s.hamstrings_force);
  put(ptForce);
  put(s.hip_force_W.x());
  put(s.hip_force_W.y());
  put(s.hip_force_W.z());
  put(-s.hip_torque_W.z());
  put(s.control.flexion_servo_torque);
  put(s.ground_reaction_W.x());
  put(s.ground_reaction_W.y());
  put(s.ground_reaction_W.z());
  const JointAngles patella = decomposeZXY(s.femur.X_WB.R.transpose() * s.patella.X_WB.R);
  put(patella.flexion * kToDeg);
  put(patella.axial * kToDeg);
  put(patella.adduction * kToDeg);
  const Vec3 pInF = s.femur.X_WB.inverse() * s.patella.X_WB.p;
  put(pInF.z() * kToMm);
  const double loaded = 0.1 * bw, unloaded = 0.01 * bw;
  put(fMed < unloaded && fLat > loaded ? 1 : 0);
  put(fLat < unloaded && fMed > loaded ? 1 : 0);
  for (const BodyMotion* motion : {&s.femur, &s.patella, &s.tibia, &s.insert}) {
    const Vec3& o = motion->X_WB.p;
    Eigen::Quaterniond q(motion->X_WB.R);
    q.normalize();
    if (q.w() < 0) q.coeffs() = -q.coeffs();
    put(o.x() * kToMm);
    put(o.y() * kToMm);
    put(o.z() * kToMm);
    put(q.w());
    put(q.x());
    put(q.y());
    put(q.z());
  }
  TKASIM_DEMAND(i == channels_.size());
}

}  // namespace tkasim
