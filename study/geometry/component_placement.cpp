#include "study/geometry/component_placement.hpp"

#include <algorithm>
#include <cmath>

#include "engine/common/input_error.hpp"

namespace tkasim::study {

void ComponentPlacement::validate() const {
  if (body != "femur" && body != "insert" && body != "tibia" && body != "patella")
    throw InputError("'" + body + "' is no body: one of femur, insert, tibia, patella");
  throwUnless(frame_origin_M.allFinite() && frame_rotation_rad.allFinite() &&
                  translation_B.allFinite() && std::isfinite(tilt_rad) &&
                  std::isfinite(internal_rad) && std::isfinite(varus_rad),
              "component placement: every angle and length must be finite");
  throwUnless(body != "patella" || varus_rad == 0,
              "component placement: a varus angle applies to femoral and tibial components, not "
              "to the patella");
}

Pose ComponentPlacement::calcX_MC() const {
  return {rotBodyXYZ(frame_rotation_rad.x(), frame_rotation_rad.y(), frame_rotation_rad.z()),
          frame_origin_M};
}

Pose ComponentPlacement::calcX_BC() const {
  const double s = body == "femur" ? 1.0 : -1.0;
  return {rotY(internal_rad) * rotZ(tilt_rad) * rotX(s * varus_rad), translation_B};
}

Vec3 calcBodyXYZAngles(const Mat3& R) {
  // R = Rx(a) Ry(b) Rz(c): R(0,2) = sin b, R(1,2) = -sin a cos b, R(2,2) = cos a cos b,
  // R(0,1) = -cos b sin c, R(0,0) = cos b cos c.
  const double sb = std::clamp(R(0, 2), -1.0, 1.0);
  const double b = std::asin(sb);
  if (std::abs(sb) > 1 - 1e-12) {  // gimbal lock: a and c turn about the same axis; c = 0
    return {std::atan2(R(2, 1), R(1, 1)), b, 0.0};
  }
  return {std::atan2(-R(1, 2), R(2, 2)), b, std::atan2(-R(0, 1), R(0, 0))};
}

Pose calcTrochlearFrame(const Vec3& p_FS) {
  const double a = std::sqrt(0.5);
  Mat3 R;
  R.col(0) = Vec3(-a, -a, 0);
  R.col(1) = Vec3(a, -a, 0);
  R.col(2) = Vec3::UnitZ();
  return {R, p_FS};
}

}  // namespace tkasim::study
