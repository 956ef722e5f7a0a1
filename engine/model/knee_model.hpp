// KneeModel: the immutable, SI form of a model (engine/MODEL.md sections 2-7), built once from
// ModelParams (knee_model_builder.cpp, the only place that knows the generator and the CAD
// importers) and shared read-only by every run (engine/STYLE.md 1). Everything a run reads is
// here, in SI; the file-unit parameters are not kept.
// Bodies: ground (ankle centre at its origin), tibia T (prescribed), insert I (fixed to T, or
// rotating about the pivot axis, T's y axis through the pivot), femur F (6 DOF, carrying the
// upper-body share as a point mass at the femoral head), patella P (6 DOF). Segment masses and
// inertias: de Leva (1996), scaled by body mass and height.
// Not copyable: the contact pairs and condyle references point into its own geometry. Movable:
// a move keeps the geometry's storage, so those pointers stay valid.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "engine/contact/cloud_blocks.hpp"
#include "engine/contact/contact_law.hpp"
#include "engine/dynamics/rigid_body.hpp"
#include "engine/geometry/contact_geometry.hpp"
#include "engine/model/ligament.hpp"
#include "engine/model/model_params.hpp"
#include "engine/model/muscle.hpp"
#include "engine/model/muscle_hill.hpp"

namespace tkasim {

enum class BodyId { Tibia, Insert, Femur, Patella };
inline constexpr int kBodyCount = 4;

// What a contact pair is to the knee, fixed when the model is built from the pair's name in
// the [contact] table: "medial_tf", "lateral_tf", "patellofemoral", "posterior_cam",
// "anterior_cam"; any other name (a third condyle, a side wall of a post, ...) is Other. The
// outputs, the initial pose and the run checks find pairs by role, never by name.
enum class ContactRole {
  MedialTibiofemoral,
  LateralTibiofemoral,
  Patellofemoral,
  PosteriorCam,
  AnteriorCam,
  Other
};
ContactRole contactRoleOf(const std::string& pair_name);

struct ContactPairModel {
  std::string name;
  ContactRole role = ContactRole::Other;
  const PointCloud* cloud = nullptr;  // into KneeModel::geometry
  CloudBlocks cloud_blocks;           // calcCloudBlocks(*cloud): block culling of the pair
  const HeightSurface* surface = nullptr;
  BodyId cloud_body = BodyId::Femur, surface_body = BodyId::Insert;
  ContactLaw law;
  double active_from_rad = -10, active_to_rad = 10;
};

struct BundleModel {
  std::string name;  // "<ligament>.<k>"
  Vec3 origin_B = Vec3::Zero(), insertion_B = Vec3::Zero();
  BlankevoortLaw law;
};

struct LigamentModel {
  std::string name;
  BodyId origin_body = BodyId::Femur, insertion_body = BodyId::Tibia;
  std::vector<BundleModel> bundles;
  double reference_strain = 0;
  bool wrap = false;
};

struct KneeModel {
  KneeModel() = default;
  KneeModel(const KneeModel&) = delete;
  KneeModel& operator=(const KneeModel&) = delete;
  KneeModel(KneeModel&&) = default;
  KneeModel& operator=(KneeModel&&) = default;

  ContactGeometry geometry;
  std::vector<ContactPairModel> contact_pairs;
  std::vector<LigamentModel> ligaments;
  // The condyles whose lowest points the outputs measure: the clouds femur.medial_condyle and
  // femur.lateral_condyle (the design's or their CAD replacements), whichever clouds the
  // contact pairs use (a density study swaps those and is still measured on the same condyle).
  const PointCloud* medial_condyle = nullptr;
  const PointCloud* lateral_condyle = nullptr;

  RigidBodyInertia femur;  // thigh + upper-body share at the hip
  RigidBodyInertia patella;
  double insert_inertia = 0;  // about the pivot axis [kg m^2]
  bool mobile_bearing = false;
  Vec3 pivot_T = Vec3::Zero();
  double insert_rotation_friction = 0;  // [N m s/rad]
  Vec3 patella_apex_P = Vec3::Zero();   // apex of the patellar dome in P [m]

  Vec3 hip_F = Vec3::Zero();                        // femoral head in F [m]
  Vec3 ankle_T = Vec3::Zero();                      // ankle centre in T [m]
  double body_weight = 0;                           // [N]
  double upper_body_mass = 0;                       // share of the HAT riding on this hip [kg]
  double shank_foot_mass = 0;                       // [kg]
  double hip_ml_stiffness = 0, hip_ml_damping = 0;  // [N/m], [N s/m]
  // activity.tibia_axial = free: the tibia turns about its long axis (T's y through ankle_T) by
  // the state y[32] on top of the activity's rotation, I_t phi'' = tau_axial - K_ankle phi.
  bool tibia_axial_free = false;
  double tibia_axial_inertia = 0;    // shank about its long axis [kg m^2]
  double ankle_axial_stiffness = 0;  // [N m/rad]
  // Balance of a squat (engine/MODEL.md section 7): the hip extensors hold the upper body's COM
  // over the foot, at ground x = com_ahead_of_ankle [m] (activity.upper_body_over_foot).
  bool upper_body_over_foot = false;
  double com_ahead_of_ankle = 0;
  // activity.kind = passive_flexion (engine/MODEL.md section 7b): a supine leg (gravity along
  // -x of the femur, whose hip holds the thigh), the tibia held, the femur flexed by a servo
  // torque about its ML axis, K (theta_d - theta) + C (theta_d' - theta'), every muscle at
  // passive_activation of its maximum; the shank's weight acts on the femur through the knee
  // as the load m_shank+foot g x_F at the shank's COM shank_com_T (the femur does not carry the
  // upper body then).
  bool passive_flexion = false;
  double flexion_servo_stiffness = 0, flexion_servo_damping = 0;  // [N m/rad], [N m s/rad]
  double passive_quadriceps_force = 0;                            // [N]
  double passive_vm_share = 0.5;                                  // VM / (VM + VL) [-]
  Vec3 shank_com_T = Vec3::Zero();                                // shank + foot COM in T [m]

  Vec3 wrap_centre_T = Vec3::Zero();  // MCL wrap sphere on the tibia [m]
  double wrap_radius = 0;
  // Where the ligaments' rest lengths are taken (engine/MODEL.md section 5): at the run's
  // starting pose, or at the seated pose of the reference flexion [rad].
  bool rest_lengths_at_start = true;
  double rest_reference_flexion = 0;

  MuscleLine vm, vl, rf_vi, hamstrings;
  Vec3 dome_centre_P = Vec3::Zero();       // centre of the patellar dome's sphere, patellar frame
  Vec3 quad_wrap_centre_F = Vec3::Zero();  // quadriceps wrap cylinder, axis along femoral z
  double quad_wrap_radius = 0;
  double quad_wrap_onset = 0, quad_wrap_blend = 0;  // [rad]
  double rf_vi_share = 0;                           // RF/VI share of the total quadriceps force
  double quad_max_force = 0, hamstrings_force = 0;  // [N]
  // muscles.hamstrings_model = "hill" (engine/MODEL.md section 6): the Hill heads, each a line
  // from its origin (on the femur, or on the pelvis: origin_on_pelvis) to its insertion on the
  // tibia, at activation hill_activation, instead of the constant hamstrings_force.
  struct HillHead {
    MuscleLine line;
    bool origin_on_pelvis = false;
    double path_beyond_insertion = 0;  // [m], added to |O - I|
    HillMuscle muscle;
  };
  std::vector<HillHead> hill_heads;
  double hill_activation = 0;

  // Controller (SI): F = F_I + kp (w - w_d) + kd (a_est - a_d), dF_I/dt = ki (w - w_d).
  double kp = 0, ki = 0, kd = 0, derivative_filter = 0.01;
  double vm_share_gain = 0;     // [1/(m s)]
  double vm_share_initial = 0;  // VM share of VM + VL at the start [-]
  double saturation_time_limit = 1;

  // The pair with a role, or nullptr (Other: the first such pair).
  const ContactPairModel* findPair(ContactRole role) const;

  // Builds from parameters (knee_model_builder.cpp); throws InputError for an inconsistent
  // model (for example a contact pair that names a missing cloud or surface).
  static KneeModel build(const ModelParams& params);
};

}  // namespace tkasim
