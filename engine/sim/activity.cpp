#include "engine/sim/activity.hpp"

#include <cmath>

#include "engine/common/units.hpp"

namespace tkasim {
using units::kDeg;

Activity::Activity(const ActivityParams& a, const Vec3& ankle_T)
    : settle_(a.settle_s),
      end_(a.duration_s),
      start_(a.start_flexion_deg * kDeg),
      leanRatio_(a.kind == "passive_flexion" ? 0.0 : a.shank_lean_ratio),  // supine: tibia held
      leanMax_(a.ankle_dorsiflexion_max_deg * kDeg),
      subtalar_(a.subtalar_deg * kDeg),
      axial_(a.tibial_rotation_deg * kDeg),
      axialPerLean_(a.tibial_rotation_per_dorsiflexion),
      ankle_T_(ankle_T) {
  std::vector<double> angles{a.start_flexion_deg};
  if (a.kind == "loops") {
    angles.push_back(a.loop_flexion_deg);
    angles.push_back(a.start_flexion_deg);
    for (int i = 0; i < a.loops; ++i) {
      angles.push_back(a.end_flexion_deg);
      angles.push_back(a.start_flexion_deg);
    }
  } else {
    angles.push_back(a.end_flexion_deg);
  }
  double total = 0;
  for (std::size_t i = 1; i < angles.size(); ++i) total += std::abs(angles[i] - angles[i - 1]);
  double t = 0;
  for (std::size_t i = 1; i < angles.size(); ++i) {
    const double T =
        total > 0 ? a.duration_s * std::abs(angles[i] - angles[i - 1]) / total : a.duration_s;
    segments_.push_back({t, t + T, angles[i - 1] * kDeg, angles[i] * kDeg});
    t += T;
  }
}

FlexionTarget Activity::calcTarget(double t) const {
  if (t <= 0 || segments_.empty()) return {start_, 0, 0};
  for (const Segment& s : segments_) {
    if (t > s.t1) continue;
    const double T = s.t1 - s.t0, tau = (t - s.t0) / T, d = s.to - s.from;
    const double w = 2 * M_PI;
    return {s.from + d * (tau - std::sin(w * tau) / w), d * (1 - std::cos(w * tau)) / T,
            d * w * std::sin(w * tau) / (T * T)};
  }
  return {segments_.back().to, 0, 0};
}

std::pair<double, double> Activity::calcLean(double desired_flexion) const {
  constexpr double w = 5 * kDeg;
  const double x = leanRatio_ * desired_flexion;
  if (x <= leanMax_ - w) return {x, leanRatio_};
  if (x >= leanMax_ + w) return {leanMax_, 0.0};
  const double u = x - leanMax_ + w;
  return {x - u * u / (4 * w), leanRatio_ * (1 - u / (2 * w))};
}

BodyMotion Activity::calcTibiaMotion(double t) const {
  const FlexionTarget f = calcTarget(t);
  const auto [lean, dLean] = calcLean(f.angle);
  const double leanRate = dLean * f.speed;
  const double axial = axial_ + axialPerLean_ * lean, axialRate = axialPerLean_ * leanRate;
  BodyMotion m;
  const Mat3 R_lean = rotZ(-lean) * rotX(subtalar_);
  m.X_WB.R = R_lean * rotY(axial);
  m.X_WB.p = -(m.X_WB.R * ankle_T_);
  m.w_WB = Vec3(0, 0, -leanRate) + axialRate * (R_lean * Vec3::UnitY());
  m.v_WBo = m.w_WB.cross(m.X_WB.p);  // rotation about the ankle at the ground origin
  return m;
}

}  // namespace tkasim
