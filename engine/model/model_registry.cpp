#include "engine/model/model_registry.hpp"

#include <algorithm>
#include <functional>
#include <map>
#include <set>
#include <tuple>
#include <type_traits>

#include "engine/common/input_error.hpp"
#include "engine/common/key_suggestion.hpp"
#include "engine/common/toml_writer.hpp"
#include "engine/dynamics/integrator_kind.hpp"

namespace tkasim {
namespace {

constexpr double kBig = 1e300;

// The T of a model, or of one of its ligament or contact-pair entries (named by `entry`), to
// read and to write.
template <class T>
struct Access {
  std::function<T&(ModelParams&, const std::string&)> get;
  std::function<const T&(const ModelParams&, const std::string&)> read;
};

// The member `member` of what `parent` reaches.
template <class S, class T>
Access<T> operator/(const Access<S>& parent, T S::*member) {
  return {[get = parent.get, member](ModelParams& m, const std::string& entry) -> T& {
            return get(m, entry).*member;
          },
          [read = parent.read, member](const ModelParams& m, const std::string& entry) -> const T& {
            return read(m, entry).*member;
          }};
}

const Access<ModelParams> kModel{
    [](ModelParams& m, const std::string&) -> ModelParams& { return m; },
    [](const ModelParams& m, const std::string&) -> const ModelParams& { return m; }};
const Access<LigamentParams> kLigament{
    [](ModelParams& m, const std::string& entry) -> LigamentParams& {
      return m.ligaments.at(entry);
    },
    [](const ModelParams& m, const std::string& entry) -> const LigamentParams& {
      return m.ligaments.at(entry);
    }};
const Access<ContactPairParams> kContactPair{
    [](ModelParams& m, const std::string& entry) -> ContactPairParams& {
      return m.contact.at(entry);
    },
    [](const ModelParams& m, const std::string& entry) -> const ContactPairParams& {
      return m.contact.at(entry);
    }};

// A field held as an enum and written as the enum's name.
struct NamedAccess {
  std::function<std::string(const ModelParams&, const std::string&)> read;
  std::function<void(ModelParams&, const std::string&, const std::string&)> set;
};

using Accessor = std::variant<Access<double>, Access<int>, Access<bool>, Access<std::string>,
                              Access<Vec3mm>, Access<std::vector<BundleParams>>, NamedAccess>;

struct FieldDef {
  std::string key;  // a fixed field's key path; an entry field's name in its entry
  FieldInfo info;
  Accessor access;
  std::vector<std::string> section;  // of a fixed field: the parts of its key before the name
  std::string name;                  // the last part of the key
};

// Fills the field list of the registry, in file order.
class Builder {
 public:
  explicit Builder(std::vector<FieldDef>& out) : out_(out) {}

  void num(const std::string& key, Access<double> a, const std::string& unit, double lo, double hi,
           const std::string& doc) {
    add(key, {FieldKind::Number, unit, lo, hi, {}, doc}, std::move(a));
  }
  void integer(const std::string& key, Access<int> a, double lo, double hi,
               const std::string& doc) {
    add(key, {FieldKind::Integer, "1", lo, hi, {}, doc}, std::move(a));
  }
  void flag(const std::string& key, Access<bool> a, const std::string& doc) {
    add(key, {FieldKind::Boolean, "", -kBig, kBig, {}, doc}, std::move(a));
  }
  void text(const std::string& key, Access<std::string> a, std::vector<std::string> choices,
            const std::string& doc) {
    add(key, {FieldKind::Text, "", -kBig, kBig, std::move(choices), doc}, std::move(a));
  }
  // An enum field, written as toName(value) and read with fromName.
  template <class E>
  void named(const std::string& key, Access<E> a, std::string (*toName)(E),
             E (*fromName)(const std::string&), std::vector<std::string> choices,
             const std::string& doc) {
    NamedAccess named{
        [read = a.read, toName](const ModelParams& m, const std::string& entry) {
          return toName(read(m, entry));
        },
        [get = a.get, fromName](ModelParams& m, const std::string& entry, const std::string& name) {
          get(m, entry) = fromName(name);
        }};
    add(key, {FieldKind::Text, "", -kBig, kBig, std::move(choices), doc}, std::move(named));
  }
  void vec(const std::string& key, Access<Vec3mm> a, const std::string& unit,
           const std::string& doc) {
    add(key, {FieldKind::Vector3, unit, -kBig, kBig, {}, doc}, std::move(a));
  }
  void bundles(const std::string& key, Access<std::vector<BundleParams>> a,
               const std::string& doc) {
    add(key, {FieldKind::Bundles, "mm, N", -kBig, kBig, {}, doc}, std::move(a));
  }

  // The ligament and contact-pair entries come before the next field.
  void markLigaments() { ligaments_before_ = out_.size(); }
  void markContactPairs() { contact_before_ = out_.size(); }
  std::size_t ligamentsBefore() const { return ligaments_before_; }
  std::size_t contactBefore() const { return contact_before_; }

 private:
  void add(const std::string& key, FieldInfo info, Accessor access) {
    FieldDef def{key, std::move(info), std::move(access), {}, {}};
    std::size_t begin = 0;
    for (std::size_t dot = key.find('.'); dot != std::string::npos; dot = key.find('.', begin)) {
      def.section.push_back(key.substr(begin, dot - begin));
      begin = dot + 1;
    }
    def.name = key.substr(begin);
    out_.push_back(std::move(def));
  }

  std::vector<FieldDef>& out_;
  std::size_t ligaments_before_ = 0, contact_before_ = 0;
};

void addCondyle(Builder& f, const std::string& p, const Access<CondyleParams>& c) {
  f.num(p + "ml_mm", c / &CondyleParams::ml_mm, "mm", -60, 60,
        "ML position of the distal low point in the femoral frame");
  f.num(p + "distal_radius_mm", c / &CondyleParams::distal_radius_mm, "mm", 5, 200,
        "sagittal radius, distal arc");
  f.num(p + "mid_radius_mm", c / &CondyleParams::mid_radius_mm, "mm", 5, 200,
        "sagittal radius, middle arc");
  f.num(p + "posterior_radius_mm", c / &CondyleParams::posterior_radius_mm, "mm", 5, 200,
        "sagittal radius, posterior arc");
  f.num(p + "distal_mid_transition_deg", c / &CondyleParams::distal_mid_transition_deg, "deg", -30,
        120, "flexion angle where the distal arc meets the middle arc");
  f.num(p + "mid_posterior_transition_deg", c / &CondyleParams::mid_posterior_transition_deg, "deg",
        0, 150, "flexion angle where the middle arc meets the posterior arc");
  f.num(p + "coronal_radius_mm", c / &CondyleParams::coronal_radius_mm, "mm", 5, 500,
        "coronal radius of the condyle");
  f.num(p + "width_mm", c / &CondyleParams::width_mm, "mm", 2, 60,
        "ML width of the articulating band (cloud)");
  f.num(p + "anterior_extent_deg", c / &CondyleParams::anterior_extent_deg, "deg", -60, 0,
        "profile angle where the cloud starts (anterior)");
  f.num(p + "posterior_extent_deg", c / &CondyleParams::posterior_extent_deg, "deg", 90, 170,
        "profile angle where the cloud ends (posterior)");
}

void addPlateau(Builder& f, const std::string& p, const Access<PlateauParams>& c) {
  f.num(p + "dwell_ap_mm", c / &PlateauParams::dwell_ap_mm, "mm", -30, 30,
        "AP position of the dwell (lowest) point in the insert frame");
  f.num(p + "dwell_ml_mm", c / &PlateauParams::dwell_ml_mm, "mm", -60, 60,
        "ML position of the dwell point");
  f.num(p + "sagittal_conformity", c / &PlateauParams::sagittal_conformity, "1", 0, 0.98,
        "femoral distal radius / plateau sagittal radius (0 = flat)");
  f.num(p + "coronal_conformity", c / &PlateauParams::coronal_conformity, "1", 0, 0.98,
        "femoral coronal radius / plateau coronal radius (0 = flat)");
  f.num(p + "anterior_lip_mm", c / &PlateauParams::anterior_lip_mm, "mm", 0, 20,
        "height of the anterior edge above the dwell point");
  f.num(p + "posterior_lip_mm", c / &PlateauParams::posterior_lip_mm, "mm", 0, 20,
        "height of the posterior edge above the dwell point");
  f.num(p + "length_ap_mm", c / &PlateauParams::length_ap_mm, "mm", 10, 80,
        "AP length of the plateau");
  f.num(p + "width_ml_mm", c / &PlateauParams::width_ml_mm, "mm", 5, 60, "ML width of the plateau");
}

void addCamPost(Builder& f, const std::string& p, const Access<CamPostParams>& c) {
  f.flag(p + "enabled", c / &CamPostParams::enabled, "whether the design has this post and cam");
  f.num(p + "post_ap_mm", c / &CamPostParams::post_ap_mm, "mm", -40, 40,
        "AP position of the post's contact face (insert frame)");
  f.num(p + "post_ml_mm", c / &CamPostParams::post_ml_mm, "mm", -20, 20, "ML position of the post");
  f.num(p + "post_height_mm", c / &CamPostParams::post_height_mm, "mm", 1, 40,
        "top of the face above the dwell level");
  f.num(p + "post_base_mm", c / &CamPostParams::post_base_mm, "mm", -5, 20,
        "bottom of the face above the dwell level");
  f.num(p + "post_width_mm", c / &CamPostParams::post_width_mm, "mm", 2, 40,
        "ML width of the face");
  f.num(p + "post_rotation_deg", c / &CamPostParams::post_rotation_deg, "deg", -30, 30,
        "rotation of the post about the tibial axis (+ internal)");
  f.num(p + "post_profile_radius_mm", c / &CamPostParams::post_profile_radius_mm, "mm", 0, 1000,
        "ML convexity radius of the face (0 = flat)");
  f.num(p + "cam_ap_mm", c / &CamPostParams::cam_ap_mm, "mm", -50, 50,
        "AP position of the cam bar's axis in the femoral frame");
  f.num(p + "cam_height_mm", c / &CamPostParams::cam_height_mm, "mm", -20, 60,
        "height of the cam bar's axis in the femoral frame");
  f.num(p + "cam_ml_mm", c / &CamPostParams::cam_ml_mm, "mm", -20, 20,
        "ML position of the cam bar");
  f.num(p + "cam_radius_mm", c / &CamPostParams::cam_radius_mm, "mm", 1, 20,
        "radius of the cam bar");
  f.num(p + "cam_width_mm", c / &CamPostParams::cam_width_mm, "mm", 2, 40,
        "ML width of the cam bar");
}

// The fields of one entry, by their names in the entry.
void addContactPair(Builder& f, const Access<ContactPairParams>& c) {
  f.flag("enabled", c / &ContactPairParams::enabled, "whether the pair is evaluated");
  f.text("cloud", c / &ContactPairParams::cloud, {},
         "point cloud of the pair (femur.medial_condyle, femur.lateral_condyle, "
         "femur.posterior_cam, femur.anterior_cam, patella.dome, or an imported cloud)");
  f.text("surface", c / &ContactPairParams::surface, {},
         "surface of the pair (insert.medial_plateau, insert.lateral_plateau, "
         "insert.posterior_post, insert.anterior_post, femur.trochlea, or an imported surface)");
  f.text("law", c / &ContactPairParams::law, {"elastic_foundation", "power_law"}, "force law");
  f.num("youngs_modulus_MPa", c / &ContactPairParams::youngs_modulus_MPa, "MPa", 1, 1e6,
        "elastic foundation: E of the polyethylene");
  f.num("poissons_ratio", c / &ContactPairParams::poissons_ratio, "1", 0, 0.499,
        "elastic foundation: Poisson's ratio");
  f.num("thickness_mm", c / &ContactPairParams::thickness_mm, "mm", 0.1, 50,
        "elastic foundation: layer thickness");
  f.num("power_stiffness_MPa", c / &ContactPairParams::power_stiffness_MPa, "MPa", 1e-6, 1e6,
        "power law: pressure at 1 mm penetration");
  f.num("power_exponent", c / &ContactPairParams::power_exponent, "1", 1, 4,
        "power law: exponent m");
  f.num("damping_s_per_m", c / &ContactPairParams::damping_s_per_m, "s/m", 0, 1e4,
        "Hunt-Crossley damping c: F = p A max(0, 1 + c d')");
  f.num("friction", c / &ContactPairParams::friction, "1", 0, 2, "Coulomb friction coefficient");
  f.num("slip_velocity_mm_s", c / &ContactPairParams::slip_velocity_mm_s, "mm/s", 1e-3, 1e3,
        "friction regularisation velocity");
  f.num("edge_taper_mm", c / &ContactPairParams::edge_taper_mm, "mm", 0, 10,
        "width of the force taper inside the surface's hull edge (0: a step)");
  f.num("active_from_flexion_deg", c / &ContactPairParams::active_from_flexion_deg, "deg", -90, 180,
        "pair counts only from this flexion on");
  f.num("active_to_flexion_deg", c / &ContactPairParams::active_to_flexion_deg, "deg", -90, 180,
        "pair counts only up to this flexion");
}

// The fields of one entry, by their names in the entry.
void addLigament(Builder& f, const Access<LigamentParams>& l) {
  f.flag("enabled", l / &LigamentParams::enabled, "whether the ligament is present");
  f.text("origin_body", l / &LigamentParams::origin_body, {"femur", "patella", "tibia"},
         "body of the origin points");
  f.text("insertion_body", l / &LigamentParams::insertion_body, {"femur", "patella", "tibia"},
         "body of the insertion points");
  f.bundles(
      "bundles", l / &LigamentParams::bundles,
      "bundles: origin_mm and insertion_mm in their bodies' frames, stiffness_N per unit strain");
  f.num("transition_strain", l / &LigamentParams::transition_strain, "1", 0.001, 0.5,
        "Blankevoort transition strain e_t");
  f.num("damping_Ns", l / &LigamentParams::damping_Ns, "N s", 0, 1e4,
        "damping c: F_d = c de/dt while stretched and lengthening");
  f.num("reference_strain", l / &LigamentParams::reference_strain, "1", -0.5, 0.5,
        "strain at the reference pose, the run's starting pose unless ligament_lengths says "
        "otherwise (L0 = L / (1 + e_ref))");
  f.flag("wrap", l / &LigamentParams::wrap, "path wraps over the tibial wrap sphere (mcl_wrap)");
  f.text("source", l / &LigamentParams::source, {},
         "where the defaults come from (documentation only)");
}

void addMuscle(Builder& f, const std::string& p, const Access<MuscleParams>& m,
               const std::string& what) {
  f.vec(p + "origin_mm", m / &MuscleParams::origin_mm, "mm", "origin on the femur, femoral frame");
  f.vec(p + "insertion_mm", m / &MuscleParams::insertion_mm, "mm", "insertion on the " + what);
  f.num(p + "max_force_N", m / &MuscleParams::max_force_N, "N", 0, 1e5,
        "maximum isometric force (Lenhart 2015)");
}

void addHillMuscle(Builder& f, const std::string& p, const Access<HillMuscleParams>& m,
                   const std::string& name) {
  f.vec(p + "origin_mm", m / &HillMuscleParams::origin_mm, "mm",
        name + ": origin, femoral frame (a pelvic origin at hip angles 0)");
  f.text(p + "origin_body", m / &HillMuscleParams::origin_body, {"femur", "pelvis"},
         name +
             ": the body of the origin (pelvis: upright, following the femoral head; rigid "
             "with the femur in a passive flexion)");
  f.vec(p + "insertion_mm", m / &HillMuscleParams::insertion_mm, "mm",
        name + ": insertion on the tibia, tibial frame (the path's first tibial point)");
  f.num(p + "path_beyond_insertion_mm", m / &HillMuscleParams::path_beyond_insertion_mm, "mm", 0,
        1000,
        name +
            ": length of the path's further points on the tibia (dm.osim), added to the "
            "line's length");
  f.num(p + "max_isometric_force_N", m / &HillMuscleParams::max_isometric_force_N, "N", 0, 1e5,
        name + ": maximum isometric force (dm.osim)");
  f.num(p + "optimal_fiber_length_mm", m / &HillMuscleParams::optimal_fiber_length_mm, "mm", 0,
        1000, name + ": optimal fibre length (dm.osim)");
  f.num(p + "tendon_slack_length_mm", m / &HillMuscleParams::tendon_slack_length_mm, "mm", 0, 1000,
        name + ": tendon slack length (dm.osim)");
  f.num(p + "pennation_at_optimal_deg", m / &HillMuscleParams::pennation_at_optimal_deg, "deg", 0,
        80, name + ": pennation angle at optimal fibre length (dm.osim)");
}

enum class EntryMap { None, Ligaments, Contact };

struct Registry {
  std::vector<FieldDef> fixed;              // in file order
  std::vector<FieldDef> ligament, contact;  // the fields of one entry, in file order
  std::size_t ligaments_before = 0;         // the ligament entries come before fixed[i]
  std::size_t contact_before = 0;
  std::map<std::string, const FieldDef*, std::less<>> fixed_by_key;
  std::map<std::string, const FieldDef*, std::less<>> ligament_by_name, contact_by_name;
  std::set<std::string, std::less<>> sections;  // key paths that hold fixed fields
};

void addFixedFields(Builder& f) {
  const Access<ModelParams>& m = kModel;

  f.text("name", m / &ModelParams::name, {}, "model name (used in result files)");
  f.text("ligament_set", m / &ModelParams::ligament_set, {"ps", "pcr"},
         "default ligaments: ps (posterior-stabilised, no cruciates) or pcr (with the PCL); read "
         "first");

  const auto d = m / &ModelParams::design;
  addCondyle(f, "design.femur.medial.", d / &DesignParams::femur / &FemurParams::medial);
  addCondyle(f, "design.femur.lateral.", d / &DesignParams::femur / &FemurParams::lateral);
  f.num("design.femur.cloud_spacing_mm", d / &DesignParams::femur / &FemurParams::cloud_spacing_mm,
        "mm", 0.2, 10, "spacing of the condyle, cam and patella point clouds");
  const auto ins = d / &DesignParams::insert;
  f.text("design.insert.bearing", ins / &InsertParams::bearing, {"fixed", "mobile"},
         "fixed bearing or rotating platform");
  addPlateau(f, "design.insert.medial.", ins / &InsertParams::medial);
  addPlateau(f, "design.insert.lateral.", ins / &InsertParams::lateral);
  f.num("design.insert.tilt_deg", ins / &InsertParams::tilt_deg, "deg", -15, 20,
        "posterior slope of the plateaus (+ posterior down)");
  f.num("design.insert.ml_offset_mm", ins / &InsertParams::ml_offset_mm, "mm", -20, 20,
        "shifts both plateaus (+ lateral)");
  f.num("design.insert.pivot_ap_mm", ins / &InsertParams::pivot_ap_mm, "mm", -30, 30,
        "rotating platform: pivot AP position in the tibial frame");
  f.num("design.insert.pivot_ml_mm", ins / &InsertParams::pivot_ml_mm, "mm", -30, 30,
        "rotating platform: pivot ML position (+ lateral)");
  f.num("design.insert.rotation_friction_Nmm_s", ins / &InsertParams::rotation_friction_Nmm_s,
        "N mm s/rad", 0, 1e6, "rotating platform: friction torque -mu_rot * omega");
  f.num("design.insert.mass_g", ins / &InsertParams::mass_g, "g", 1, 1000,
        "insert mass (rotating platform)");
  f.integer("design.insert.fit_degree", ins / &InsertParams::fit_degree, 2, 10,
            "degree of the plateau surface polynomials");
  addCamPost(f, "design.posterior_cam.", d / &DesignParams::posterior_cam);
  addCamPost(f, "design.anterior_cam.", d / &DesignParams::anterior_cam);
  const auto tr = d / &DesignParams::trochlea;
  f.num("design.trochlea.groove_radius_mm", tr / &TrochleaParams::groove_radius_mm, "mm", 10, 100,
        "sagittal radius of the groove bottom");
  f.num("design.trochlea.centre_ap_mm", tr / &TrochleaParams::centre_ap_mm, "mm", -30, 30,
        "AP position of that arc's centre, femoral frame");
  f.num("design.trochlea.centre_height_mm", tr / &TrochleaParams::centre_height_mm, "mm", 0, 80,
        "height of that arc's centre, femoral frame");
  f.num("design.trochlea.depth_mm", tr / &TrochleaParams::depth_mm, "mm", 0, 20,
        "facet height above the groove bottom at half width");
  f.num("design.trochlea.width_mm", tr / &TrochleaParams::width_mm, "mm", 10, 70,
        "ML width of the trochlear surface");
  f.num("design.trochlea.superior_ml_shift_mm", tr / &TrochleaParams::superior_ml_shift_mm, "mm",
        -15, 15, "ML shift of the superior end of the groove (+ lateral)");
  f.num("design.trochlea.inferior_rotation_deg", tr / &TrochleaParams::inferior_rotation_deg, "deg",
        -20, 20, "internal rotation of the inferior part of the groove");
  f.num("design.trochlea.extent_deg", tr / &TrochleaParams::extent_deg, "deg", 20, 80,
        "half-angle of the groove arc around the trochlear axis");
  f.integer("design.trochlea.fit_degree", tr / &TrochleaParams::fit_degree, 2, 12,
            "degree of the trochlear surface polynomial");
  const auto pa = d / &DesignParams::patella;
  f.num("design.patella.dome_radius_mm", pa / &PatellaParams::dome_radius_mm, "mm", 5, 60,
        "patellar dome radius");
  f.num("design.patella.diameter_mm", pa / &PatellaParams::diameter_mm, "mm", 10, 60,
        "patellar button diameter");
  f.num("design.patella.dome_height_mm", pa / &PatellaParams::dome_height_mm, "mm", 2, 30,
        "dome apex above the base plane");
  f.num("design.patella.mass_g", pa / &PatellaParams::mass_g, "g", 5, 500, "patella with button");

  const auto s = m / &ModelParams::subject;
  f.num("subject.body_mass_kg", s / &SubjectParams::body_mass_kg, "kg", 20, 250, "body mass");
  f.num("subject.height_mm", s / &SubjectParams::height_mm, "mm", 1000, 2300,
        "body height (segment lengths scale with it)");
  f.num("subject.hip_ml_stiffness_N_per_mm", s / &SubjectParams::hip_ml_stiffness_N_per_mm, "N/mm",
        0, 1e4, "ML spring at the hip (the other leg)");
  f.num("subject.hip_ml_damping_Ns_per_mm", s / &SubjectParams::hip_ml_damping_Ns_per_mm, "N s/mm",
        0, 1e4, "ML damper at the hip");
  f.num("subject.leg_share", s / &SubjectParams::leg_share, "1", 0.05, 1,
        "share of the weight above the knee carried by this leg");

  f.markLigaments();
  f.vec("mcl_wrap.centre_mm", m / &ModelParams::mcl_wrap / &WrapSphereParams::centre_mm, "mm",
        "wrap sphere centre on the tibia, tibial frame");
  f.num("mcl_wrap.radius_mm", m / &ModelParams::mcl_wrap / &WrapSphereParams::radius_mm, "mm", 1,
        60, "wrap sphere radius");
  f.flag("ligament_lengths.update_initial",
         m / &ModelParams::ligament_lengths / &LigamentLengthParams::update_initial,
         "ligament rest lengths from the reference strains at each run's starting pose (true) or "
         "at the seated pose of reference_flexion_deg (false, the default: the same pose for every "
         "activity; a rise that takes them at its squat pulls the capsule tight at extension)");
  f.num("ligament_lengths.reference_flexion_deg",
        m / &ModelParams::ligament_lengths / &LigamentLengthParams::reference_flexion_deg, "deg",
        -10, 150,
        "flexion of the pose in which the reference strains hold, when update_initial is false");

  const auto mu = m / &ModelParams::muscles;
  addMuscle(f, "muscles.vm.", mu / &MusclesParams::vm, "patella, patellar frame");
  addMuscle(f, "muscles.vl.", mu / &MusclesParams::vl, "patella, patellar frame");
  addMuscle(f, "muscles.rf_vi.", mu / &MusclesParams::rf_vi, "patella, patellar frame");
  addMuscle(f, "muscles.hamstrings.", mu / &MusclesParams::hamstrings, "tibia, tibial frame");
  f.vec("muscles.wrap_centre_mm", mu / &MusclesParams::wrap_centre_mm, "mm",
        "a point on the axis of the quadriceps wrap cylinder (axis along the femoral ML axis), "
        "femoral frame; default: the default trochlea's arc centre");
  f.num("muscles.wrap_radius_mm", mu / &MusclesParams::wrap_radius_mm, "mm", 1, 100,
        "radius of the quadriceps wrap cylinder (default: the default groove radius 30 mm + 4 mm "
        "to the quadriceps tendon's centreline; DM's OpenSim model: 29.5 mm)");
  f.num("muscles.wrap_onset_deg", mu / &MusclesParams::wrap_onset_deg, "deg", 0, 180,
        "flexion beyond which the quadriceps may wrap over the cylinder (0: wherever the path "
        "meets it)");
  f.num("muscles.wrap_blend_deg", mu / &MusclesParams::wrap_blend_deg, "deg", 0.1, 60,
        "flexion range over which the wrap engages, centred on the onset");
  f.num("muscles.hamstrings_force_N", mu / &MusclesParams::hamstrings_force_N, "N", 0, 1e4,
        "constant hamstrings force");
  f.text("muscles.hamstrings_model", mu / &MusclesParams::hamstrings_model, {"constant", "hill"},
         "hamstrings: constant (hamstrings_force_N along muscles.hamstrings) or hill (the four "
         "Hill-type heads bflh, bfsh, semimem, semiten: engine/MODEL.md section 6)");
  f.num("muscles.hill_activation", mu / &MusclesParams::hill_activation, "1", 0, 1,
        "activation of the Hill hamstrings outside a passive flexion (default: the constant "
        "force's 100 N over the dm.osim heads' 2801 N maximum)");
  addHillMuscle(f, "muscles.bflh.", mu / &MusclesParams::bflh, "biceps femoris long head");
  addHillMuscle(f, "muscles.bfsh.", mu / &MusclesParams::bfsh, "biceps femoris short head");
  addHillMuscle(f, "muscles.semimem.", mu / &MusclesParams::semimem, "semimembranosus");
  addHillMuscle(f, "muscles.semiten.", mu / &MusclesParams::semiten, "semitendinosus");
  f.num("muscles.quadriceps_max_force_N", mu / &MusclesParams::quadriceps_max_force_N, "N", 1, 1e5,
        "cap of the controller's quadriceps force (default: 1.3 x the isometric sum of the heads, "
        "since the quadriceps work eccentrically in a bend)");

  const auto c = m / &ModelParams::controller;
  f.num("controller.kp_N_s_per_deg", c / &ControllerParams::kp_N_s_per_deg, "N s/deg", 0, 1e6,
        "gain on the flexion speed error");
  f.num("controller.ki_N_per_deg", c / &ControllerParams::ki_N_per_deg, "N/deg", 0, 1e7,
        "gain on the flexion angle error (integral of speed error)");
  f.num("controller.kd_N_s2_per_deg", c / &ControllerParams::kd_N_s2_per_deg, "N s^2/deg", 0, 1e5,
        "gain on the flexion acceleration error (filtered)");
  f.num("controller.derivative_filter_s", c / &ControllerParams::derivative_filter_s, "s", 1e-4, 1,
        "time constant of the derivative filter");
  f.num("controller.vm_share_gain_per_mm_s", c / &ControllerParams::vm_share_gain_per_mm_s,
        "1/(mm s)", 0, 100,
        "VM share rate per mm of ML drift of the patellar dome centre from where it seated while "
        "settling (slow: the VM/VL split corrects drift over seconds; at 0.5 it saturates within a "
        "second of the bend)");
  f.num("controller.vm_share_initial", c / &ControllerParams::vm_share_initial, "1", 0.05, 0.95,
        "initial VM share of VM + VL");
  f.num("controller.saturation_time_limit_s", c / &ControllerParams::saturation_time_limit_s, "s",
        0.01, 100, "stop when the quadriceps stay capped this long");

  f.markContactPairs();

  const auto a = m / &ModelParams::activity;
  f.text("activity.kind", a / &ActivityParams::kind,
         {"deep_knee_bend", "rise", "loops", "passive_flexion"},
         "the activity (passive_flexion: a supine leg flexed by a servo, muscles at "
         "passive_muscle_activation, engine/MODEL.md section 7b)");
  f.num("activity.start_flexion_deg", a / &ActivityParams::start_flexion_deg, "deg", 0, 150,
        "flexion at the start (the defaults are a bend's: a rise sets both ends, e.g. 55 -> 0)");
  f.num("activity.end_flexion_deg", a / &ActivityParams::end_flexion_deg, "deg", 0, 150,
        "flexion at the end (a bend: above the start; a rise: below it)");
  f.num("activity.duration_s", a / &ActivityParams::duration_s, "s", 0.05, 100,
        "duration of the activity (after settling)");
  f.num("activity.settle_s", a / &ActivityParams::settle_s, "s", 0, 10,
        "hold at the start flexion before the activity");
  f.text("activity.start_pose", a / &ActivityParams::start_pose, {"equilibrium", "seated"},
         "dynamic solver: start at the static equilibrium of the start flexion (a run whose start "
         "has none ends not_converged) or at the seated pose, settling during the hold");
  f.num("activity.loop_flexion_deg", a / &ActivityParams::loop_flexion_deg, "deg", 0, 150,
        "loops: flexion of the settling loop");
  f.integer("activity.loops", a / &ActivityParams::loops, 1, 20,
            "loops: number of full flexion-extension loops after the settling loop");
  f.num("activity.shank_lean_ratio", a / &ActivityParams::shank_lean_ratio, "1", 0, 1,
        "tibia forward lean (ankle dorsiflexion, foot flat) = ratio * desired flexion, up to "
        "ankle_dorsiflexion_max_deg (0.5: the hip descends over the ankle)");
  f.num("activity.ankle_dorsiflexion_max_deg", a / &ActivityParams::ankle_dorsiflexion_max_deg,
        "deg", 1, 90,
        "the ankle's dorsiflexion limit: the shank lean saturates there (smoothly, over +-5 deg); "
        "38 deg: squatting with the heels down (Hemmerich 2006)");
  f.flag("activity.upper_body_over_foot", a / &ActivityParams::upper_body_over_foot,
         "balance: the hip extensors hold the upper body's COM over the foot (a torque on the "
         "femur, W_HAT (x_hip - x_COM) about ground z); false: its weight acts at the hip alone");
  f.num("activity.com_ahead_of_ankle_mm", a / &ActivityParams::com_ahead_of_ankle_mm, "mm", -200,
        300,
        "upper_body_over_foot: the ground x of the upper body's COM ahead of the ankle centre");
  f.num("activity.subtalar_deg", a / &ActivityParams::subtalar_deg, "deg", -20, 20,
        "tibia rotation about the subtalar axis (+ inversion)");
  f.num("activity.tibial_rotation_deg", a / &ActivityParams::tibial_rotation_deg, "deg", -30, 30,
        "tibia rotation about its long axis (+ internal)");
  f.num("activity.tibial_rotation_per_dorsiflexion",
        a / &ActivityParams::tibial_rotation_per_dorsiflexion, "1", -1, 1,
        "internal rotation of the tibia about its long axis per unit of shank lean (ankle "
        "dorsiflexion with the foot fixed: 2.1 deg per 10 deg, Hintermann, Nigg & Cole 1995)");
  f.text("activity.tibia_axial", a / &ActivityParams::tibia_axial, {"prescribed", "free"},
         "the tibia's rotation about its long axis: prescribed (tibial_rotation_deg + "
         "tibial_rotation_per_dorsiflexion * lean) or free (a degree of freedom about the tibial "
         "axis through the ankle, held at that neutral by ankle_axial_stiffness_Nm_per_deg; the "
         "Kansas knee simulator leaves the ankle free in axial rotation); dynamic solver only");
  f.num("activity.ankle_axial_stiffness_Nm_per_deg",
        a / &ActivityParams::ankle_axial_stiffness_Nm_per_deg, "N m/deg", 0, 1000,
        "tibia_axial = free: torsional stiffness of the foot-ankle complex about the tibial axis "
        "(0: free)");
  f.num("activity.passive_muscle_activation", a / &ActivityParams::passive_muscle_activation, "1",
        0, 1,
        "passive_flexion: every muscle's force as this fraction of its maximum force (0.02: "
        "OpenSim-JAM's passive flexion of the DM knee)");
  f.num("activity.flexion_servo_stiffness_Nm_per_deg",
        a / &ActivityParams::flexion_servo_stiffness_Nm_per_deg, "N m/deg", 0.1, 1e5,
        "passive_flexion: the flexion servo's torque per degree of flexion error");
  f.num("activity.flexion_servo_damping_Nm_s_per_deg",
        a / &ActivityParams::flexion_servo_damping_Nm_s_per_deg, "N m s/deg", 0, 1e4,
        "passive_flexion: the flexion servo's torque per degree/s of flexion speed error");
  f.text("activity.solver", a / &ActivityParams::solver, {"dynamic", "quasi_static"},
         "dynamic (forward dynamics) or quasi_static (static equilibrium at each output flexion)");
  f.num("activity.quasi_static_step_deg", a / &ActivityParams::quasi_static_step_deg, "deg", 0.01,
        30, "quasi_static: flexion step between poses");
  f.num("activity.quasi_static_tolerance_N", a / &ActivityParams::quasi_static_tolerance_N, "N",
        1e-8, 10, "quasi_static: largest force (and torque / 50 mm) left unbalanced at a pose");

  const auto in = m / &ModelParams::integrator;
  f.named("integrator.method", in / &IntegratorParams::method, toString, parseIntegratorKind,
          {toString(IntegratorKind::CvodeBdf), toString(IntegratorKind::DormandPrince45)},
          "cvode_bdf (stiff, default) or dopri45 (explicit)");
  f.num("integrator.rel_tol", in / &IntegratorParams::rel_tol, "1", 1e-10, 1e-1,
        "relative error tolerance");
  f.num("integrator.abs_tol_mm", in / &IntegratorParams::abs_tol_mm, "mm", 1e-8, 1,
        "absolute tolerance of positions (of angles: this value per metre, in rad)");
  f.num("integrator.abs_tol_velocity_mm_s", in / &IntegratorParams::abs_tol_velocity_mm_s, "mm/s",
        1e-8, 1e3,
        "absolute tolerance of velocities (of angular velocities: this value per metre, in rad/s)");
  f.integer("integrator.max_order", in / &IntegratorParams::max_order, 1, 5,
            "cvode_bdf: highest BDF order");
  f.num("integrator.max_step_s", in / &IntegratorParams::max_step_s, "s", 1e-6, 1, "largest step");
  f.text("integrator.jacobian", in / &IntegratorParams::jacobian,
         {"analytic", "difference_quotient"},
         "cvode_bdf: the Newton matrix's Jacobian by stages with analytic contact (analytic) or "
         "CVODE's difference quotients of the whole right-hand side");
  f.num("output.sample_rate_Hz", m / &ModelParams::output / &OutputParams::sample_rate_Hz, "Hz", 1,
        10000, "output sample rate");
}

Registry buildRegistry() {
  Registry r;
  Builder fixed(r.fixed);
  addFixedFields(fixed);
  r.ligaments_before = fixed.ligamentsBefore();
  r.contact_before = fixed.contactBefore();
  Builder ligament(r.ligament);
  addLigament(ligament, kLigament);
  Builder contact(r.contact);
  addContactPair(contact, kContactPair);
  for (const FieldDef& def : r.fixed) {
    r.fixed_by_key.emplace(def.key, &def);
    std::string section;
    for (const std::string& part : def.section) {
      section += (section.empty() ? "" : ".") + part;
      r.sections.insert(section);
    }
  }
  for (const FieldDef& def : r.ligament) r.ligament_by_name.emplace(def.key, &def);
  for (const FieldDef& def : r.contact) r.contact_by_name.emplace(def.key, &def);
  return r;
}

// Built once, on first use (thread-safe static initialisation), and never changed.
const Registry& registry() {
  static const Registry r = buildRegistry();
  return r;
}

constexpr std::string_view kLigamentsPrefix = "ligaments.", kContactPrefix = "contact.";

// What a key path names: a field, and for an entry field the map and the entry name.
struct ResolvedKey {
  const FieldDef* def = nullptr;
  EntryMap map = EntryMap::None;
  std::string entry;
};

ResolvedKey resolveKey(std::string_view key) {
  const Registry& r = registry();
  for (const auto& [prefix, map, fields] :
       {std::tuple{kLigamentsPrefix, EntryMap::Ligaments, &r.ligament_by_name},
        std::tuple{kContactPrefix, EntryMap::Contact, &r.contact_by_name}}) {
    if (!key.starts_with(prefix)) continue;
    const std::string_view rest = key.substr(prefix.size());
    const std::size_t dot = rest.find('.');
    if (dot == std::string_view::npos || !isModelEntryName(rest.substr(0, dot))) return {};
    const auto found = fields->find(rest.substr(dot + 1));
    if (found == fields->end()) return {};
    return {found->second, map, std::string(rest.substr(0, dot))};
  }
  const auto found = r.fixed_by_key.find(key);
  return found == r.fixed_by_key.end() ? ResolvedKey{}
                                       : ResolvedKey{found->second, EntryMap::None, {}};
}

bool hasEntry(const ModelParams& m, EntryMap map, const std::string& entry) {
  switch (map) {
    case EntryMap::None:
      return true;
    case EntryMap::Ligaments:
      return m.ligaments.count(entry) > 0;
    case EntryMap::Contact:
      return m.contact.count(entry) > 0;
  }
  return false;
}

ModelValue readValue(const FieldDef& def, const ModelParams& m, const std::string& entry) {
  return std::visit(
      [&](const auto& access) -> ModelValue {
        if constexpr (std::is_same_v<std::decay_t<decltype(access)>, NamedAccess>) {
          return access.read(m, entry);
        } else {
          using T = std::decay_t<decltype(access.read(m, entry))>;
          return ModelValue(std::in_place_type<T>, access.read(m, entry));
        }
      },
      def.access);
}

// Each field of a model with its entry name ("" for a fixed field), in file order.
void forEachField(
    const ModelParams& m,
    const std::function<void(const FieldDef&, const ModelField&, const std::string&)>& visit) {
  const Registry& r = registry();
  const auto visit_entries = [&](const auto& entries, const std::vector<FieldDef>& fields,
                                 const std::string& map) {
    for (const auto& [entry, params] : entries) {
      for (const FieldDef& def : fields) {
        visit(def, {map + "." + entry + "." + def.key, {map, entry}, def.key, &def.info}, entry);
      }
    }
  };
  for (std::size_t i = 0; i <= r.fixed.size(); ++i) {
    if (i == r.ligaments_before) visit_entries(m.ligaments, r.ligament, "ligaments");
    if (i == r.contact_before) visit_entries(m.contact, r.contact, "contact");
    if (i == r.fixed.size()) break;
    const FieldDef& def = r.fixed[i];
    visit(def, {def.key, def.section, def.name, &def.info}, "");
  }
}

std::string formatVec(const Vec3mm& v) {
  std::string out = "[";
  out.append(formatTomlFloat(v[0])).append(", ").append(formatTomlFloat(v[1])).append(", ");
  return out.append(formatTomlFloat(v[2])).append("]");
}

const char* describeExpectedKind(FieldKind kind) {
  switch (kind) {
    case FieldKind::Number:
      return "expected a number";
    case FieldKind::Integer:
      return "expected an integer";
    case FieldKind::Boolean:
      return "expected true or false";
    case FieldKind::Text:
      return "expected a string";
    case FieldKind::Vector3:
      return "expected an array of 3 numbers [x, y, z]";
    case FieldKind::Bundles:
      return "expected an array of bundle tables";
  }
  return "expected a value";
}

}  // namespace

bool isModelEntryName(std::string_view name) {
  if (name.empty()) return false;
  for (const char c : name) {
    const bool allowed = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') ||
                         (c >= '0' && c <= '9') || c == '_' || c == '-';
    if (!allowed) return false;
  }
  return true;
}

const FieldInfo* findModelField(std::string_view key) {
  const ResolvedKey resolved = resolveKey(key);
  return resolved.def != nullptr ? &resolved.def->info : nullptr;
}

bool isModelSection(std::string_view key) {
  if (registry().sections.count(key) > 0) return true;
  for (const std::string_view prefix : {kLigamentsPrefix, kContactPrefix}) {
    if (key == prefix.substr(0, prefix.size() - 1)) return true;
    if (key.starts_with(prefix) && isModelEntryName(key.substr(prefix.size()))) return true;
  }
  return false;
}

std::optional<ModelValue> getModelValue(const ModelParams& model, std::string_view key) {
  const ResolvedKey resolved = resolveKey(key);
  if (resolved.def == nullptr || !hasEntry(model, resolved.map, resolved.entry)) {
    return std::nullopt;
  }
  return readValue(*resolved.def, model, resolved.entry);
}

void setModelValue(ModelParams& model, std::string_view key, ModelValue value) {
  const ResolvedKey resolved = resolveKey(key);
  if (resolved.def == nullptr) {
    throw InputError("unknown key: no model parameter has this name", "", 0, std::string(key));
  }
  checkModelValue(resolved.def->info, value, std::string(key));
  if (resolved.map == EntryMap::Ligaments) model.ligaments.try_emplace(resolved.entry);
  if (resolved.map == EntryMap::Contact) model.contact.try_emplace(resolved.entry);
  std::visit(
      [&](const auto& access) {
        if constexpr (std::is_same_v<std::decay_t<decltype(access)>, NamedAccess>) {
          access.set(model, resolved.entry, std::get<std::string>(value));
        } else {
          using T = std::decay_t<decltype(access.get(model, resolved.entry))>;
          access.get(model, resolved.entry) = std::move(std::get<T>(value));
        }
      },
      resolved.def->access);
}

void checkModelValue(const FieldInfo& field, const ModelValue& value, const std::string& key) {
  const auto fail = [&](const std::string& message) { throw InputError(message, "", 0, key); };
  if (value.index() != static_cast<std::size_t>(field.kind)) {
    const bool described = field.kind == FieldKind::Number || field.kind == FieldKind::Integer ||
                           field.kind == FieldKind::Text;
    std::string message = describeExpectedKind(field.kind);
    if (described) message.append(" ").append(describeModelField(field));
    fail(message);
  }
  switch (field.kind) {
    case FieldKind::Number: {
      const double v = std::get<double>(value);
      if (!(v >= field.min && v <= field.max)) {
        fail("value " + formatTomlFloat(v) + " is out of range " + describeModelField(field));
      }
      return;
    }
    case FieldKind::Integer: {
      const int v = std::get<int>(value);
      if (!(v >= field.min && v <= field.max)) {
        fail("value " + std::to_string(v) + " is out of range " + describeModelField(field));
      }
      return;
    }
    case FieldKind::Text: {
      const std::string& v = std::get<std::string>(value);
      if (!field.choices.empty() &&
          std::find(field.choices.begin(), field.choices.end(), v) == field.choices.end()) {
        fail("'" + v + "' is not allowed: " + describeModelField(field) +
             formatSuggestion(v, field.choices));
      }
      return;
    }
    case FieldKind::Bundles: {
      const auto& bundles = std::get<std::vector<BundleParams>>(value);
      for (std::size_t i = 0; i < bundles.size(); ++i) {
        checkModelValue(bundleStiffnessField(), bundles[i].stiffness_N,
                        key + "[" + std::to_string(i) + "].stiffness_N");
      }
      return;
    }
    case FieldKind::Boolean:
    case FieldKind::Vector3:
      return;
  }
}

const FieldInfo& bundleStiffnessField() {
  static const FieldInfo field{FieldKind::Number, "N", 0, 1e7, {}, "stiffness per unit strain"};
  return field;
}

void forEachModelValue(const ModelParams& model,
                       const std::function<void(const ModelField&, const ModelValue&)>& visit) {
  forEachField(model, [&](const FieldDef& def, const ModelField& field, const std::string& entry) {
    visit(field, readValue(def, model, entry));
  });
}

std::vector<std::string> listModelKeys(const ModelParams& model) {
  std::vector<std::string> keys;
  forEachField(model, [&](const FieldDef&, const ModelField& field, const std::string&) {
    keys.push_back(field.key);
  });
  return keys;
}

std::vector<std::string> listModelKeysNear(std::string_view key, const ModelParams* model) {
  ModelParams defaults;
  if (model == nullptr) {
    defaults.ligaments = defaultLigaments("pcr");
    defaults.contact = defaultContactPairs();
    model = &defaults;
  }
  std::vector<std::string> keys = listModelKeys(*model);
  const Registry& r = registry();
  for (const auto& [prefix, fields] :
       {std::pair{kLigamentsPrefix, &r.ligament}, std::pair{kContactPrefix, &r.contact}}) {
    if (!key.starts_with(prefix)) continue;
    const std::string_view rest = key.substr(prefix.size());
    const std::string entry(rest.substr(0, rest.find('.')));
    for (const FieldDef& def : *fields) keys.push_back(std::string(prefix) + entry + "." + def.key);
  }
  return keys;
}

std::string formatModelValue(const ModelValue& value) {
  switch (static_cast<FieldKind>(value.index())) {
    case FieldKind::Number:
      return formatTomlFloat(std::get<double>(value));
    case FieldKind::Integer:
      return std::to_string(std::get<int>(value));
    case FieldKind::Boolean:
      return std::get<bool>(value) ? "true" : "false";
    case FieldKind::Text:
      return quoteTomlString(std::get<std::string>(value));
    case FieldKind::Vector3:
      return formatVec(std::get<Vec3mm>(value));
    case FieldKind::Bundles: {
      const auto& bundles = std::get<std::vector<BundleParams>>(value);
      std::string s = "[";
      for (std::size_t i = 0; i < bundles.size(); ++i) {
        const BundleParams& b = bundles[i];
        s.append(i ? "," : "").append("\n  { origin_mm = ").append(formatVec(b.origin_mm));
        s.append(", insertion_mm = ").append(formatVec(b.insertion_mm));
        s.append(", stiffness_N = ").append(formatTomlFloat(b.stiffness_N)).append(" }");
      }
      return s + (bundles.empty() ? "]" : "\n]");
    }
  }
  return {};
}

std::string describeModelField(const FieldInfo& field) {
  std::string out;
  if (!field.unit.empty()) out.append("[").append(field.unit).append("]");
  if (field.kind == FieldKind::Number || field.kind == FieldKind::Integer) {
    out.append(" range ").append(formatTomlFloat(field.min)).append(" .. ");
    out.append(formatTomlFloat(field.max));
  }
  if (!field.choices.empty()) {
    out += " one of:";
    for (const std::string& choice : field.choices) out.append(" ").append(choice);
  }
  return out;
}

}  // namespace tkasim
