// KneeModel::build: the only code that knows where geometry comes from. The parametric
// generator (engine/design) makes the design's surfaces and clouds; surfaces and clouds imported
// from CAD ([geometry], geometry_imports.hpp) replace those of the same name or add to them.
// Everything else converts the parameters to SI once, binds each contact pair to its geometry
// and role, and derives the segment inertias.
#include <set>

#include "engine/common/input_error.hpp"
#include "engine/common/units.hpp"
#include "engine/design/implant_generator.hpp"
#include "engine/model/geometry_imports.hpp"
#include "engine/model/knee_model.hpp"

namespace tkasim {
namespace {
using units::kDeg;
using units::kMm;

Vec3 mm(const Vec3mm& v) {
  return Vec3(v[0], v[1], v[2]) * kMm;
}

BodyId bodyOf(const std::string& name, const std::string& key) {
  if (name == "femur") return BodyId::Femur;
  if (name == "patella") return BodyId::Patella;
  if (name == "insert") return BodyId::Insert;
  if (name == "tibia") return BodyId::Tibia;
  throw InputError("unknown body '" + name + "'", "", 0, key);
}

// de Leva (1996) segment parameters for the default subject; lengths as fractions of height.
constexpr double kThighMass = 0.1416, kThighCom = 0.4095, kThighGyration = 0.329,
                 kThighLongGyration = 0.149;
constexpr double kShankMass = 0.0433, kFootMass = 0.0137, kShankLongGyration = 0.103;
constexpr double kShankCom = 0.4459;  // from the knee, fraction of the shank's length
constexpr double kThighLength = 0.2425, kShankLength = 0.2493;  // of body height

// Built-in features of the generator that a design may switch off.
const std::set<std::string> kOptionalGeometry = {"insert.posterior_post", "femur.posterior_cam",
                                                 "insert.anterior_post", "femur.anterior_cam"};
}  // namespace

KneeModel KneeModel::build(const ModelParams& p) {
  KneeModel m;
  m.geometry = generateImplant(p.design);
  for (const auto& [name, s] : p.geometry.surfaces)
    m.geometry.putSurface(buildImportedSurface(name, s));
  for (const auto& [name, c] : p.geometry.clouds) m.geometry.putCloud(buildImportedCloud(name, c));
  m.medial_condyle = m.geometry.findCloud("femur.medial_condyle");
  m.lateral_condyle = m.geometry.findCloud("femur.lateral_condyle");

  for (const auto& [name, cp] : p.contact) {
    if (!cp.enabled) continue;
    const std::string key = "contact." + name;
    const PointCloud* cloud = m.geometry.findCloud(cp.cloud);
    const HeightSurface* surface = m.geometry.findSurface(cp.surface);
    if (!cloud && kOptionalGeometry.count(cp.cloud)) continue;  // feature not in this design
    if (!surface && kOptionalGeometry.count(cp.surface)) continue;
    if (!cloud)
      throw InputError("names a missing point cloud '" + cp.cloud + "'", "", 0, key + ".cloud");
    if (!surface)
      throw InputError("names a missing surface '" + cp.surface + "'", "", 0, key + ".surface");
    ContactPairModel pair;
    pair.name = name;
    pair.role = contactRoleOf(name);
    pair.cloud = cloud;
    pair.cloud_blocks = calcCloudBlocks(*cloud);
    pair.surface = surface;
    pair.cloud_body = bodyOf(cloud->body, key + ".cloud");
    pair.surface_body = bodyOf(surface->body(), key + ".surface");
    if (pair.cloud_body == pair.surface_body)
      throw InputError("cloud and surface are on the same body", "", 0, key);
    ContactLaw& law = pair.law;
    law.kind = cp.law == "power_law" ? ContactLawKind::PowerLaw : ContactLawKind::ElasticFoundation;
    law.youngs_modulus = cp.youngs_modulus_MPa * units::kMPa;
    law.poissons_ratio = cp.poissons_ratio;
    law.thickness = cp.thickness_mm * kMm;
    law.power_stiffness = cp.power_stiffness_MPa * units::kMPa;
    law.power_exponent = cp.power_exponent;
    law.damping = cp.damping_s_per_m;
    law.friction = cp.friction;
    law.slip_velocity = cp.slip_velocity_mm_s * kMm;
    law.edge_taper = cp.edge_taper_mm * kMm;
    law.validate();
    pair.active_from_rad = cp.active_from_flexion_deg * kDeg;
    pair.active_to_rad = cp.active_to_flexion_deg * kDeg;
    m.contact_pairs.push_back(pair);
  }

  for (const auto& [name, lp] : p.ligaments) {
    if (!lp.enabled) continue;
    LigamentModel lig;
    lig.name = name;
    lig.origin_body = bodyOf(lp.origin_body, "ligaments." + name + ".origin_body");
    lig.insertion_body = bodyOf(lp.insertion_body, "ligaments." + name + ".insertion_body");
    lig.reference_strain = lp.reference_strain;
    lig.wrap = lp.wrap;
    for (std::size_t k = 0; k < lp.bundles.size(); ++k) {
      BundleModel b;
      b.name = name + "." + std::to_string(k + 1);
      b.origin_B = mm(lp.bundles[k].origin_mm);
      b.insertion_B = mm(lp.bundles[k].insertion_mm);
      b.law = {lp.bundles[k].stiffness_N, lp.transition_strain, lp.damping_Ns};
      lig.bundles.push_back(b);
    }
    m.ligaments.push_back(lig);
  }

  // Segments (de Leva), the femur carrying the upper-body share at the femoral head.
  const SubjectParams& s = p.subject;
  const double H = s.height_mm * kMm, M = s.body_mass_kg;
  const double thighLength = kThighLength * H;
  m.hip_F = Vec3(0, thighLength, 0);
  m.ankle_T = Vec3(0, -kShankLength * H, 0);
  m.body_weight = M * units::kGravity;
  const double thighMass = kThighMass * M;
  m.shank_foot_mass = (kShankMass + kFootMass) * M;
  m.upper_body_mass = s.leg_share * (M - 2 * (thighMass + m.shank_foot_mass));
  throwUnless(m.upper_body_mass > 0, "subject.leg_share leaves no upper-body load on the hip");
  m.passive_flexion = p.activity.kind == "passive_flexion";
  if (m.passive_flexion) m.upper_body_mass = 0;  // supine: the upper body lies on the table
  // Shank (COM at kShankCom of its length from the knee) and foot (at the ankle) together.
  m.shank_com_T = (kShankMass * kShankCom + kFootMass) / (kShankMass + kFootMass) * m.ankle_T;
  const Vec3 thighCom_F = m.hip_F - Vec3(0, kThighCom * thighLength, 0);
  const double mass = thighMass + m.upper_body_mass;
  const Vec3 com = (thighMass * thighCom_F + m.upper_body_mass * m.hip_F) / mass;
  const double rT = kThighGyration * thighLength, rL = kThighLongGyration * thighLength;
  Mat3 I = Vec3(thighMass * rT * rT, thighMass * rL * rL, thighMass * rT * rT).asDiagonal();
  auto parallel = [](double mPoint, const Vec3& d) {
    return Mat3(mPoint * (d.squaredNorm() * Mat3::Identity() - d * d.transpose()));
  };
  I += parallel(thighMass, thighCom_F - com) + parallel(m.upper_body_mass, m.hip_F - com);
  m.femur = {mass, com, I};
  const PatellaParams& pa = p.design.patella;
  const double pm = pa.mass_g * 1e-3, pr = 0.5 * pa.diameter_mm * kMm;
  m.patella = {
      pm, Vec3(-0.4 * pa.dome_height_mm * kMm, 0, 0),
      Mat3(Vec3(0.5 * pm * pr * pr, 0.25 * pm * pr * pr, 0.25 * pm * pr * pr).asDiagonal())};
  const InsertParams& ins = p.design.insert;
  m.mobile_bearing = ins.bearing == "mobile";
  m.pivot_T = Vec3(ins.pivot_ap_mm * kMm, 0, ins.pivot_ml_mm * kMm);
  m.insert_rotation_friction = ins.rotation_friction_Nmm_s * kMm;
  const double a = 0.075, b = 0.05, im = ins.mass_g * 1e-3;  // a 75 x 50 mm plate
  m.insert_inertia = im * (a * a + b * b) / 12 + im * m.pivot_T.squaredNorm();
  m.patella_apex_P = Vec3(-pa.dome_height_mm * kMm, 0, 0);
  m.hip_ml_stiffness = s.hip_ml_stiffness_N_per_mm / kMm;
  m.hip_ml_damping = s.hip_ml_damping_Ns_per_mm / kMm;
  m.upper_body_over_foot = p.activity.upper_body_over_foot;
  m.tibia_axial_free = p.activity.tibia_axial == "free";
  const double rShank = kShankLongGyration * kShankLength * H;  // the foot stays on the ground
  m.tibia_axial_inertia = kShankMass * M * rShank * rShank;
  m.ankle_axial_stiffness = p.activity.ankle_axial_stiffness_Nm_per_deg / kDeg;
  m.com_ahead_of_ankle = p.activity.com_ahead_of_ankle_mm * kMm;
  m.wrap_centre_T = mm(p.mcl_wrap.centre_mm);
  m.wrap_radius = p.mcl_wrap.radius_mm * kMm;
  m.rest_lengths_at_start = p.ligament_lengths.update_initial;
  m.rest_reference_flexion = units::degToRad(p.ligament_lengths.reference_flexion_deg);

  const MusclesParams& mu = p.muscles;
  m.vm = {mm(mu.vm.origin_mm), mm(mu.vm.insertion_mm)};
  m.vl = {mm(mu.vl.origin_mm), mm(mu.vl.insertion_mm)};
  m.rf_vi = {mm(mu.rf_vi.origin_mm), mm(mu.rf_vi.insertion_mm)};
  m.hamstrings = {mm(mu.hamstrings.origin_mm), mm(mu.hamstrings.insertion_mm)};
  m.dome_centre_P = Vec3((pa.dome_radius_mm - pa.dome_height_mm) * kMm, 0, 0);
  m.quad_wrap_centre_F = mm(mu.wrap_centre_mm);
  m.quad_wrap_radius = mu.wrap_radius_mm * kMm;
  m.quad_wrap_onset = mu.wrap_onset_deg * kDeg;
  m.quad_wrap_blend = mu.wrap_blend_deg * kDeg;
  const double quadSum = mu.vm.max_force_N + mu.vl.max_force_N + mu.rf_vi.max_force_N;
  throwUnless(quadSum > 0, "muscles: the quadriceps heads have no force");
  m.rf_vi_share = mu.rf_vi.max_force_N / quadSum;
  m.quad_max_force = mu.quadriceps_max_force_N;
  m.hamstrings_force = mu.hamstrings_force_N;
  m.hill_activation = mu.hill_activation;
  // dm.osim's ActiveForceLengthCurve minimum_value, the same for every muscle (OpenSim's
  // default is 0.1).
  constexpr double kDmActiveMinimum = 0;
  if (mu.hamstrings_model == "hill") {
    m.hamstrings_force = 0;
    for (const HillMuscleParams* h : {&mu.bflh, &mu.bfsh, &mu.semimem, &mu.semiten}) {
      const HillMuscleParameters hp{h->max_isometric_force_N, h->optimal_fiber_length_mm * kMm,
                                    h->tendon_slack_length_mm * kMm,
                                    units::degToRad(h->pennation_at_optimal_deg), kDmActiveMinimum};
      m.hill_heads.push_back({{mm(h->origin_mm), mm(h->insertion_mm)},
                              h->origin_body == "pelvis",
                              h->path_beyond_insertion_mm * kMm,
                              HillMuscle(hp)});
    }
  }
  if (m.passive_flexion) {
    const double act = p.activity.passive_muscle_activation;
    m.passive_quadriceps_force = act * quadSum;
    m.passive_vm_share = mu.vm.max_force_N / (mu.vm.max_force_N + mu.vl.max_force_N);
    if (m.hill_heads.empty()) m.hamstrings_force = act * mu.hamstrings.max_force_N;
    m.hill_activation = act;
    m.flexion_servo_stiffness = p.activity.flexion_servo_stiffness_Nm_per_deg / kDeg;
    m.flexion_servo_damping = p.activity.flexion_servo_damping_Nm_s_per_deg / kDeg;
  }

  const ControllerParams& c = p.controller;
  m.kp = c.kp_N_s_per_deg / kDeg;
  m.ki = c.ki_N_per_deg / kDeg;
  m.kd = c.kd_N_s2_per_deg / kDeg;
  m.derivative_filter = c.derivative_filter_s;
  m.vm_share_gain = c.vm_share_gain_per_mm_s / kMm;
  m.vm_share_initial = c.vm_share_initial;
  m.saturation_time_limit = c.saturation_time_limit_s;
  return m;
}

}  // namespace tkasim
