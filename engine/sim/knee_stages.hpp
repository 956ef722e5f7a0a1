// The knee's equations of motion as stages over (const KneeModel&, state, KneeData&), in the
// manner of MuJoCo's mj_fwdPosition / mj_fwdVelocity / ... and Pinocchio's algorithms: free
// functions, the model const, everything computed written to KneeData (knee_data.hpp). A
// solver chooses how to drive them; all solvers share them:
//
//   y, tibia ──1 calcBodyMotions──▶ motions, knee angles        (wrenches cleared)
//            ──2 calcContactForces──▶ + contact pairs            ┐
//            ──3 calcLigamentForces──▶ + ligament bundles        │ calcKneeLoads: every force
//            ──4 calcMuscleForces──▶ + quadriceps, hamstrings    │ element, in this order
//            ──5 calcExternalLoads──▶ + hip spring; hip, ground  ┘
//            ──6 calcStateDerivative──▶ ydot (Newton-Euler, insert rotation, controller rates)
//
// The dynamic solver (KneeSystem) runs 1, its controllers (calcControl: the muscle drive from
// the flexion speed error), 2-5 and 6 at every right-hand side. A static solver runs 1 at a
// pose with zero velocities, 2-5 with its own muscle drive (the quadriceps force an unknown)
// and reads the residual from 6's accelerations. Each force stage adds equal and opposite
// wrenches (about body origins, in W) to data.wrench, so Newton's third law holds stage by
// stage, and records its elements' forces; a new force element is a new stage (or a part of
// one) added to calcKneeLoads, with its outputs in KneeData.
// Newton-Euler per free body about its COM in W: m a = F + m g, I_W w' = tau - w x I_W w,
// q' = 1/2 (0, w) (x) q (rigid_body.hpp).
#pragma once

#include <vector>

#include "engine/sim/knee_data.hpp"

namespace tkasim {

// 1. Body motions: the tibia as prescribed (with tibia_axial_free turned about its long axis
// through the ankle by y[32], y[33]), the insert (fixed to it, or rotated about the pivot
// axis by y[26], y[27]), femur and patella from their 13 states; the knee angles in Grood &
// Suntay's JCS (R_TF = Ry(r) Rx(a) Rz(f), knee_state.hpp) and the flexion rate from
// w_rel (in T) = rdot y + adot Ry(r) x + fdot Ry(r) Rx(a) z. Starts an evaluation: sets data.t and
// clears data.wrench.
void calcBodyMotions(const KneeModel& model, double t, const BodyMotion& prescribed_tibia,
                     const double* y, KneeData& data);
// The tibia: the activity's motion, turned about T's y axis through the ankle centre by y[32]
// at rate y[33] when tibia_axial_free (else as prescribed).
BodyMotion calcTibiaMotion(const KneeModel& model, const BodyMotion& prescribed, const double* y);
BodyMotion calcFemurMotion(const KneeModel& model, const double* y);
BodyMotion calcPatellaMotion(const KneeModel& model, const double* y);
BodyMotion calcInsertMotion(const KneeModel& model, const BodyMotion& tibia, const double* y);

// 2. Contact: every pair active at the knee flexion (active_from_rad <= f <= active_to_rad)
// evaluated by evaluateContactPair (contact_pair.hpp) on its bodies' motions; inactive pairs
// give zeros.
void calcContactForces(const KneeModel& model, KneeData& data);

// 3. Ligaments: each bundle's path (straight, or over the tibial wrap sphere: ligament.hpp),
// strain e = L / L0 - 1 with L0 from the calibration, strain rate dL/dt / L0 (dL/dt from the
// end points' velocities along the path, the tangent points moving with the tibia), and the
// Blankevoort force F >= 0 pulling origin and insertion along the path; when wrapped the tibia
// takes the rest (-F along each end's direction at its tangent point).
void calcLigamentForces(const KneeModel& model, const KneeCalibration& calibration, KneeData& data);
// Bundle lengths L [m] at given body motions, in ligament order (for rest lengths).
std::vector<double> calcBundleLengths(const KneeModel& model, const BodyMotion& tibia,
                                      const BodyMotion& femur, const BodyMotion& patella);

// 4. Muscles (muscle.hpp): the quadriceps force of the drive split between the heads, each
// pulling the patella at its insertion along its direction (blended over the femoral wrap
// cylinder by the wrap weight at the knee flexion) and the femur opposite at the same point;
// the hamstrings' constant force between femur (origin) and tibia (insertion), or the Hill
// heads' length-dependent forces (muscle_hill.hpp; a pelvic origin passes its pull to the femur
// at the hip centre, engine/MODEL.md section 6). Heads with no force apply nothing.
void calcMuscleForces(const KneeModel& model, const MuscleDrive& drive, KneeData& data);

// 5. External loads: the hip spring-damper standing for the other leg acts on the femur at the
// femoral head, F_z = -k (z - z_rest) - c dz/dt (the upper-body share is part of the femur's
// mass, its weight at the COM); with upper_body_over_foot the hip extensors' torque
// calcHipExtensorTorque_W. Records the hip load (spring + upper-body weight) and torque, the
// knee's load on tibia + insert and the ground reaction R = -F_knee + m_shank+foot g
// (quasi-static shank). Runs after every other force stage.
void calcExternalLoads(const KneeModel& model, const KneeCalibration& calibration, KneeData& data);
// The squat's balance (engine/MODEL.md section 7): the upper body's weight W_HAT = m_HAT g rides
// on the femoral head at hip_W; the hip extensors hold its COM over the foot at ground
// x = com_ahead_of_ankle, a torque on the femur (its reaction is on the pelvis, whose orientation
// is prescribed) tau_z = -W_HAT (x_COM - x_hip) about ground z [N m]. The knee then carries
// W_HAT (x_knee - x_COM) instead of W_HAT (x_knee - x_hip). Zero unless upper_body_over_foot.
Vec3 calcHipExtensorTorque_W(const KneeModel& model, const Vec3& hip_W);

// Stages 2-5 in order, with the muscle drive given; with time_contact the wall time of stage 2
// goes to data.contact_seconds.
void calcKneeLoads(const KneeModel& model, const KneeCalibration& calibration,
                   const MuscleDrive& drive, KneeData& data, bool time_contact = false);
// Stages 3-5 in order (calcKneeLoads after the contact stage): the analytic Jacobian
// (knee_jacobian.hpp) differentiates contact itself and these by finite differences.
void calcLoadsAfterContact(const KneeModel& model, const KneeCalibration& calibration,
                           const MuscleDrive& drive, KneeData& data);

// The dynamic solver's controllers at time t (engine/MODEL.md section 6): the flexion
// controller (flexion_controller.hpp) on the flexion speed error gives the quadriceps force;
// the VM share y[30] (clamped to [0.05, 0.95]) moves at rate g (z_dome - y[31]) against the
// drift of the dome centre's ML position in F from its seat y[31], which follows it with time
// constant 0.05 s while settling (t < 0) and then holds. Fills data.control.
void calcControl(const KneeModel& model, double t, const FlexionTarget& target, const double* y,
                 KneeData& data);

// 6. State derivative: Newton-Euler of femur and patella from data.wrench (with gravity), the
// insert's rotation about the pivot axis (I theta'' = a . tau_pivot - mu_rot theta'; 0 for a
// fixed bearing), the tibia's about its long axis (calcTibiaAxialTorque; 0 unless
// tibia_axial_free) and the controller rates of data.control. Returns false when some entry of
// ydot is not finite.
bool calcStateDerivative(const KneeModel& model, const double* y, const KneeData& data,
                         double* ydot);
// The torque of data.wrench on the insert about the pivot axis (tibial y through pivot_T) [N m].
double calcInsertPivotTorque(const KneeModel& model, const KneeData& data);
// tibia_axial_free: the torque of data.wrench on tibia and insert about the tibial long axis
// through the ankle centre [N m] (+ as Ry: internal); a mobile insert passes on only its pivot
// friction, mu_rot insert_rate, of its torque about the pivot axis (its inertia is neglected).
// The state derivative turns the tibia with I_t phi'' = tau - K_ankle phi.
double calcTibiaAxialTorque(const KneeModel& model, const KneeData& data, double insert_rate);

}  // namespace tkasim
