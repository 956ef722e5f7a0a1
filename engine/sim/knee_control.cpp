// The dynamic solver's controllers of knee_stages.hpp (calcControl).
#include <algorithm>

#include "engine/sim/flexion_controller.hpp"
#include "engine/sim/knee_stages.hpp"

namespace tkasim {
namespace {
constexpr double kSeatTau_s = 0.05;  // the seated patellar ML position follows it while settling
constexpr double kMinVmShare = 0.05, kMaxVmShare = 0.95;
}  // namespace

void calcControl(const KneeModel& m, double t, const FlexionTarget& target, const double* y,
                 KneeData& data) {
  const double* c = y + kControlState;
  if (m.passive_flexion) {  // the servo flexes; the muscles stay at their passive force
    KneeControl& out = data.control;
    out = KneeControl{};
    out.target = target;
    out.drive = {m.passive_quadriceps_force, m.passive_vm_share};
    out.flexion_servo_torque = m.flexion_servo_stiffness * (target.angle - data.knee.flexion) +
                               m.flexion_servo_damping * (target.speed - data.flexion_rate);
    return;
  }
  const FlexionControllerOutput ctl =
      calcFlexionController({m.kp, m.ki, m.kd, m.derivative_filter, m.quad_max_force}, c[0], c[1],
                            data.flexion_rate, target.speed, target.acceleration);
  KneeControl& out = data.control;
  out.target = target;
  out.drive = {ctl.force, std::clamp(c[2], kMinVmShare, kMaxVmShare)};
  out.saturated = ctl.saturated;
  out.integral_rate = ctl.integral_rate;
  out.filter_rate = ctl.filter_rate;
  // VM/VL split: countering the drift of the dome centre's ML position in the femoral frame
  // (not the patellar frame's origin, which also moves with tilt) from where the patella seated
  // itself while settling.
  const double domeMl = (data.femur.X_WB.inverse() * (data.patella.X_WB * m.dome_centre_P)).z();
  const double shareRate = m.vm_share_gain * (domeMl - c[3]);
  out.seat_rate = t < 0 ? (domeMl - c[3]) / kSeatTau_s : 0.0;
  out.vm_share_rate =
      (c[2] >= kMaxVmShare && shareRate > 0) || (c[2] <= kMinVmShare && shareRate < 0) ? 0.0
                                                                                       : shareRate;
}

}  // namespace tkasim
