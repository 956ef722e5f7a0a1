// Parameter structs of a model, in file units (mm, degrees, N, s, MPa) as named by each field's
// suffix; KneeModel converts them to SI once. Defaults: a posterior-stabilised fixed-bearing
// design and a 75 kg, 1.75 m subject doing a deep knee bend (engine/MODEL.md section 9).
// Every field's key path, unit, range and documentation live in model_registry.cpp, which is
// what parses, validates and prints model files (`tkasim defaults`).
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include "engine/dynamics/integrator_kind.hpp"

namespace tkasim {

using Vec3mm = std::array<double, 3>;

struct CondyleParams {
  double ml_mm = 0;                // ML position of the distal low point in F
  double distal_radius_mm = 38.8;  // sagittal radius from the anterior end to the 1st transition
  double mid_radius_mm = 27.2;
  double posterior_radius_mm = 17.9;
  double distal_mid_transition_deg = 15;
  double mid_posterior_transition_deg = 80;
  double coronal_radius_mm = 35;
  double width_mm = 24;              // ML width of the articulating band
  double anterior_extent_deg = -10;  // sagittal profile angle where the cloud starts
  double posterior_extent_deg = 140;
};

struct FemurParams {
  CondyleParams medial{.ml_mm = -25.5};
  CondyleParams lateral{.ml_mm = 25.5};
  double cloud_spacing_mm = 1.6;  // point spacing of the condyle, cam and patella clouds
};

struct PlateauParams {
  double dwell_ap_mm = -2;
  double dwell_ml_mm = 0;
  double sagittal_conformity = 0.669;  // femoral distal radius / plateau sagittal radius (0 = flat)
  double coronal_conformity = 0.6;     // femoral coronal radius / plateau coronal radius (0 = flat)
  double anterior_lip_mm = 3.6;        // height of the anterior edge above the dwell point
  double posterior_lip_mm = 3.6;       // height of the posterior edge above the dwell point
  double length_ap_mm = 44;
  double width_ml_mm = 30;
};

struct InsertParams {
  std::string bearing = "fixed";  // "fixed" or "mobile" (rotating platform)
  PlateauParams medial{.dwell_ml_mm = -25.5};
  PlateauParams lateral{.dwell_ml_mm = 25.5};
  double tilt_deg = 0;      // posterior slope of the plateaus relative to the tray
  double ml_offset_mm = 0;  // shifts both plateaus medial(-)/lateral(+)
  double pivot_ap_mm = 0;   // rotating-platform pivot position in T
  double pivot_ml_mm = 0;
  double rotation_friction_Nmm_s = 50;  // mu_rot: torque -mu_rot * omega [N mm s/rad]
  double mass_g = 60;
  int fit_degree = 6;
};

// A post face (on the insert) and the cam bar (on the femur) that meets it.
struct CamPostParams {
  bool enabled = true;
  double post_ap_mm = -5;  // AP position of the post face in the insert frame
  double post_ml_mm = 0;
  double post_height_mm = 22;  // top of the face above the dwell level
  double post_base_mm = 2;     // bottom of the face
  double post_width_mm = 16;
  double post_rotation_deg = 0;        // about the tibial axis (+ internal)
  double post_profile_radius_mm = 40;  // ML convexity of the face (0 = flat)
  double cam_ap_mm = -20;              // cam bar centre in F
  double cam_height_mm = 33;
  double cam_ml_mm = 0;
  double cam_radius_mm = 6;
  double cam_width_mm = 16;
};

struct TrochleaParams {
  double groove_radius_mm = 30;  // sagittal radius of the groove bottom about its centre
  double centre_ap_mm = 0;       // centre of that arc in F
  double centre_height_mm = 30;
  double depth_mm = 6;  // facet height above the groove bottom at half width
  double width_mm = 36;
  double superior_ml_shift_mm = 0;   // ML shift of the superior end of the groove (+ lateral)
  double inferior_rotation_deg = 0;  // internal rotation of the inferior part
  double extent_deg = 75;            // half-angle of the groove arc around the trochlear axis
  int fit_degree = 12;               // the arc is steep at its ends: degree 12 fits it to ~6 um RMS
};

struct PatellaParams {
  double dome_radius_mm = 19.1;
  double diameter_mm = 38.1;
  double dome_height_mm = 9.5;
  double mass_g = 50;
};

struct DesignParams {
  FemurParams femur;
  InsertParams insert;
  CamPostParams posterior_cam;  // PS
  CamPostParams anterior_cam{.enabled = false,
                             .post_ap_mm = 12,
                             .post_height_mm = 14,
                             .post_rotation_deg = 0,
                             .cam_ap_mm = 22,
                             .cam_height_mm = 8};
  TrochleaParams trochlea;
  PatellaParams patella;
};

struct SubjectParams {
  double body_mass_kg = 75;
  double height_mm = 1750;
  double hip_ml_stiffness_N_per_mm = 5;  // spring standing for the other leg
  double hip_ml_damping_Ns_per_mm = 0.5;
  double leg_share = 0.5;  // share of the weight above the knee each leg carries
};

struct BundleParams {
  Vec3mm origin_mm{};      // on the origin body (femur or patella), its frame
  Vec3mm insertion_mm{};   // on the insertion body (tibia or patella)
  double stiffness_N = 0;  // k per unit strain

  friend bool operator==(const BundleParams&, const BundleParams&) = default;
};

struct LigamentParams {
  bool enabled = true;
  std::string origin_body = "femur";
  std::string insertion_body = "tibia";
  std::vector<BundleParams> bundles;
  double transition_strain = 0.06;
  double damping_Ns = 3;        // c in F_d = c * d(eps)/dt, while stretched and lengthening
  double reference_strain = 0;  // strain at the reference pose (LigamentLengthParams)
  bool wrap = false;            // wraps over the tibial wrap sphere (superficial MCL)
  std::string source;           // where the defaults come from
};

// Where the ligaments' rest lengths L0 = L / (1 + e_ref) are taken (engine/MODEL.md section 5): at
// the seated pose of a reference flexion, the pose in which the reference strains were measured
// (the default, for every activity: a deep knee bend starts there, a rise far from it), or at
// each run's starting pose ("update initial ligament lengths").
struct LigamentLengthParams {
  bool update_initial = false;
  double reference_flexion_deg = 5;  // the default deep knee bend starts there
};

struct WrapSphereParams {
  Vec3mm centre_mm{-3.0, -9.2, -29.7};  // on the tibia, T frame (dm.osim Med_Lig_r)
  double radius_mm = 19;
};

struct MuscleParams {
  Vec3mm origin_mm{};
  Vec3mm insertion_mm{};  // on the patella (quadriceps) or tibia (hamstrings)
  double max_force_N = 0;
};

// A Hill-type muscle of the hamstrings (engine/model/muscle_hill.hpp; dm.osim's
// Millard2012EquilibriumMuscle parameters), from an origin on the femur or the pelvis to an
// insertion on the tibia. "pelvis": the point is fixed in a pelvis whose axes are the ground's
// and whose origin follows the femoral head (the squat's upright pelvis; the femur takes the pull
// at the hip centre), or, in a passive flexion, rigid with the femur (OpenSim-JAM's supine leg:
// the hip is locked).
struct HillMuscleParams {
  Vec3mm origin_mm{};                   // femoral frame (the pelvis's point at hip angles 0)
  std::string origin_body = "femur";    // "femur" or "pelvis"
  Vec3mm insertion_mm{};                // tibial frame
  double path_beyond_insertion_mm = 0;  // the path's further length fixed on the tibia
  double max_isometric_force_N = 0;
  double optimal_fiber_length_mm = 0;
  double tendon_slack_length_mm = 0;
  double pennation_at_optimal_deg = 0;
};

struct MusclesParams {
  MuscleParams vm{{10, 180, -15}, {3, 18, -8}, 1444};
  MuscleParams vl{{8, 240, 20}, {3, 18, 8}, 2255};
  MuscleParams rf_vi{{15, 300, 0}, {3, 20, 0}, 1873};
  MuscleParams hamstrings{{-30, 350, 0}, {-25, -40, 0}, 2802};
  // Quadriceps wrap cylinder on the femur, axis along the femoral ML axis: the default
  // trochlea's arc (centre (0, 30) mm, groove radius 30 mm) plus 4 mm to the tendon's centreline.
  Vec3mm wrap_centre_mm{0, 30, 0};
  double wrap_radius_mm = 34;
  double wrap_onset_deg = 0;  // the path may wrap beyond this flexion (blended over wrap_blend_deg)
  double wrap_blend_deg = 20;
  double hamstrings_force_N = 100;  // constant force
  // "constant": the hamstrings line above at hamstrings_force_N; "hill": the four Hill heads
  // below at activation hill_activation (passive flexion: activity.passive_muscle_activation).
  std::string hamstrings_model = "constant";
  double hill_activation = 0.0357;  // 100 N (the constant force) / 2801 N (the heads' F_max)
  HillMuscleParams bflh, bfsh, semimem, semiten;
  double quadriceps_max_force_N = 7200;  // eccentric: ~1.3 x the isometric sum 5572 N
};

struct ControllerParams {
  double kp_N_s_per_deg = 40;    // on flexion speed error
  double ki_N_per_deg = 1500;    // on its integral (the flexion angle error)
  double kd_N_s2_per_deg = 0.5;  // on its derivative (filtered)
  double derivative_filter_s = 0.01;
  double vm_share_gain_per_mm_s =
      0.02;  // VM share rate per mm of the dome centre's ML drift from its seat
  double vm_share_initial = 0.4;
  double saturation_time_limit_s = 1.0;  // stop when capped this long
};

// The defaults of a contact pair, also those of a ContactLaw made directly (contact_law.hpp).
struct ContactPairParams {
  bool enabled = true;
  std::string cloud;                       // name of a cloud (see the geometry section)
  std::string surface;                     // name of a surface
  std::string law = "elastic_foundation";  // or "power_law"
  double youngs_modulus_MPa = 46.3;
  double poissons_ratio = 0.46;
  double thickness_mm = 5;
  double power_stiffness_MPa = 10;  // pressure at 1 mm penetration (power law)
  double power_exponent = 1;
  double damping_s_per_m = 20;
  double friction = 0.04;
  double slip_velocity_mm_s = 5;
  double edge_taper_mm = 0.5;            // area taper inside the hull edge
  double active_from_flexion_deg = -90;  // pair counts only between these flexion angles
  double active_to_flexion_deg = 180;
};

struct ActivityParams {
  std::string kind = "deep_knee_bend";  // deep_knee_bend, rise, loops, passive_flexion
  double start_flexion_deg = 5;
  double end_flexion_deg = 120;
  double duration_s = 6;
  double settle_s = 0.5;  // hold at the start flexion before the activity
  // Dynamic solver's start: "equilibrium" (the static equilibrium at the start flexion,
  // engine/sim/quasi_static.hpp) or "seated" (the seated initial pose, settling in the hold).
  std::string start_pose = "equilibrium";
  double loop_flexion_deg = 35;  // loops: the settling loop bends to this first
  int loops = 1;
  double shank_lean_ratio = 0.5;  // tibia forward lean = ratio * desired flexion, up to ...
  double ankle_dorsiflexion_max_deg = 38;  // ... the ankle's dorsiflexion limit (foot flat)
  bool upper_body_over_foot = true;        // hip extensors hold the upper body's COM over the foot
  double com_ahead_of_ankle_mm = 0;        // where over the foot (ground x from the ankle centre)
  double subtalar_deg = 0;                 // constant subtalar (inversion) rotation of the tibia
  double tibial_rotation_deg = 0;          // constant internal rotation of the tibia about its axis
  double tibial_rotation_per_dorsiflexion = 0.21;  // internal rotation per unit shank lean
  // The tibia's axial rotation: "prescribed" (the rotations above) or "free": a degree of
  // freedom about the tibial long axis through the ankle, the rotations above its neutral, held
  // by the foot-ankle complex's torsional stiffness (0: free, the Kansas knee simulator's ankle).
  std::string tibia_axial = "prescribed";
  double ankle_axial_stiffness_Nm_per_deg = 0;
  // passive_flexion (engine/MODEL.md section 7b): a supine leg whose flexion a servo prescribes,
  // every muscle at this fraction of its maximum force (OpenSim-JAM's passive flexion: 0.02).
  double passive_muscle_activation = 0.02;
  double flexion_servo_stiffness_Nm_per_deg = 100;
  double flexion_servo_damping_Nm_s_per_deg = 2;
  // How the activity is solved: "dynamic" (forward dynamics, engine/sim/knee_system.hpp) or
  // "quasi_static" (the static equilibrium at each output flexion, engine/sim/quasi_static.hpp).
  std::string solver = "dynamic";
  double quasi_static_step_deg = 1;        // flexion step between quasi-static poses
  double quasi_static_tolerance_N = 1e-2;  // Newton's tolerance on the equilibrium residual
};

struct IntegratorParams {
  IntegratorKind method = IntegratorKind::CvodeBdf;  // written "cvode_bdf" or "dopri45"
  double rel_tol = 1e-4;
  double abs_tol_mm = 1e-3;          // positions; angles use this per metre (rad)
  double abs_tol_velocity_mm_s = 1;  // velocities; angular velocities this per metre (rad/s)
  int max_order = 5;                 // cvode_bdf: highest BDF order
  double max_step_s = 5e-3;
  // cvode_bdf: "analytic" (the knee's Jacobian by stages, engine/sim/knee_jacobian.hpp) or
  // "difference_quotient" (CVODE's, one right-hand side per state).
  std::string jacobian = "analytic";
};

// Geometry imported from CAD (tkasim geometry writes these sections). A surface or cloud with
// the name of a generated one ("insert.medial_plateau", "femur.medial_condyle", ...) replaces it.
struct ImportedSurface {
  std::string body = "insert";
  Vec3mm origin_mm{};     // surface frame S in its body: origin
  Vec3mm rotation_deg{};  // and body-fixed X-Y-Z rotation
  int degree = 0;
  std::array<double, 2> centre_mm{};  // polynomial normalisation (u0, v0)
  std::array<double, 2> scale_mm{1, 1};
  std::vector<double>
      coefficients_mm;  // h [mm] in normalised coordinates, BivariatePolynomial order
  std::vector<std::array<double, 2>> hull_mm;  // counter-clockwise (u, v)
  std::string source;
};

struct ImportedCloud {
  std::string body = "femur";
  std::vector<Vec3mm> points_mm;
  std::vector<double> areas_mm2;
  std::string source;
};

struct GeometryImports {
  std::map<std::string, ImportedSurface> surfaces;
  std::map<std::string, ImportedCloud> clouds;
};

struct OutputParams {
  double sample_rate_Hz = 100;
};

struct ModelParams {
  std::string name = "default_ps_fb";
  std::string ligament_set = "ps";  // default ligaments: "ps" (no cruciates) or "pcr" (with PCL)
  DesignParams design;
  SubjectParams subject;
  std::map<std::string, LigamentParams> ligaments;
  WrapSphereParams mcl_wrap;
  LigamentLengthParams ligament_lengths;
  MusclesParams muscles;
  ControllerParams controller;
  std::map<std::string, ContactPairParams> contact;
  ActivityParams activity;
  IntegratorParams integrator;
  OutputParams output;
  GeometryImports geometry;
};

// The default ligament set for a design: "ps" (no cruciates), "pcr" (with PCL).
std::map<std::string, LigamentParams> defaultLigaments(const std::string& set);
std::map<std::string, ContactPairParams> defaultContactPairs();

}  // namespace tkasim
