#include "engine/sim/output_channels.hpp"

#include <cctype>
#include <initializer_list>
#include <utility>

namespace tkasim {
namespace {

// What a catalogue entry is repeated for.
enum class Per { Run, Pair, Ligament, Bundle, Body };

struct Entry {
  ChannelInfo info;
  Per per = Per::Run;
};

const std::vector<Entry>& getEntries() {
  static const std::vector<Entry> kEntries = [] {
    std::vector<Entry> e;
    auto add = [&](const char* name, const char* unit, const char* description,
                   Per per = Per::Run) {
      e.push_back({{name, unit, description}, per});
    };
    add("time", "s", "simulated time (negative: settling before the activity)");
    add("flexion", "deg",
        "knee flexion, femur relative to tibia (Grood & Suntay JCS: about the femoral ML axis)");
    add("flexion_desired", "deg", "the activity's desired flexion");
    add("medial_ap", "mm", "AP position of the medial condyle's lowest point in T");
    add("lateral_ap", "mm", "AP position of the lateral condyle's lowest point in T");
    add("medial_height", "mm", "height of the medial condyle's lowest point in T");
    add("lateral_height", "mm", "height of the lateral condyle's lowest point in T");
    add("axial_rotation", "deg",
        "femur relative to tibia about the tibial long axis (JCS), + femur external");
    add("insert_rotation", "deg", "insert relative to tibia, + external");
    add("axial_rotation_femur_insert", "deg",
        "femur relative to insert about the insert's long axis (JCS), + femur external");
    add("varus_valgus", "deg",
        "femur relative to tibia about the JCS floating axis, + varus (tibia medial of the femur)");
    add("jcs_translation_ml", "mm",
        "femoral origin relative to the tibial origin along the femoral ML axis (JCS), + lateral");
    add("jcs_translation_ap", "mm",
        "femoral origin relative to the tibial origin along the floating axis (JCS), + anterior");
    add("jcs_translation_si", "mm",
        "femoral origin relative to the tibial origin along the tibial long axis (JCS), + "
        "superior");
    add("force_tf_medial", "N", "medial tibiofemoral contact force");
    add("force_tf_lateral", "N", "lateral tibiofemoral contact force");
    add("force_tf_total", "N", "total tibiofemoral contact force (magnitude of the vector sum)");
    add("force_pf", "N", "patellofemoral contact force");
    add("force_cam_posterior", "N", "posterior cam/post contact force");
    add("force_cam_anterior", "N", "anterior cam/post contact force");
    add("cam_posterior_contact_y", "mm",
        "height of the posterior cam's centre of pressure on the post");
    add("cam_anterior_contact_y", "mm",
        "height of the anterior cam's centre of pressure on the post");
    add("contact.<pair>.force", "N", "magnitude of the pair's total force", Per::Pair);
    add("contact.<pair>.cop_x", "mm", "centre of pressure, surface frame u", Per::Pair);
    add("contact.<pair>.cop_y", "mm", "centre of pressure, surface frame height", Per::Pair);
    add("contact.<pair>.cop_z", "mm", "centre of pressure, surface frame v", Per::Pair);
    add("contact.<pair>.area", "mm^2", "contact area", Per::Pair);
    add("contact.<pair>.max_penetration", "mm", "largest penetration", Per::Pair);
    add("contact.<pair>.points", "1", "cloud points in contact", Per::Pair);
    add("ligament.<ligament>.force", "N", "sum over the ligament's bundles", Per::Ligament);
    add("ligament.<ligament>.<k>.force", "N", "one bundle", Per::Bundle);
    add("quadriceps_force", "N", "total quadriceps force (controller output)");
    add("vm_force", "N", "vastus medialis");
    add("vl_force", "N", "vastus lateralis");
    add("rf_vi_force", "N", "rectus femoris and vastus intermedius");
    add("vm_share", "1", "VM share of VM + VL");
    add("hamstrings_force", "N", "hamstrings");
    add("patellar_ligament_force", "N", "patellar tendon, sum of bundles");
    add("hip_force_x", "N", "load on the femur at the femoral head, ground x");
    add("hip_force_y", "N", "load on the femur at the femoral head, ground y");
    add("hip_force_z", "N", "load on the femur at the femoral head, ground z");
    add("hip_extension_moment", "N m",
        "hip extensors' torque on the femur that holds the upper body's COM over the foot, about "
        "-z of ground (+ extending the hip)");
    add("flexion_servo_moment", "N m",
        "passive_flexion: the flexion servo's torque on the femur about its ML axis (+ flexing): "
        "the moment that flexes the passive knee; 0 in other activities");
    add("ground_reaction_x", "N", "ground reaction from the ankle reaction, ground x");
    add("ground_reaction_y", "N", "ground reaction from the ankle reaction, ground y");
    add("ground_reaction_z", "N", "ground reaction from the ankle reaction, ground z");
    add("patella_flexion", "deg", "patella relative to the femoral component");
    add("patella_tilt", "deg", "patella relative to the femoral component (about its long axis)");
    add("patella_spin", "deg", "patella relative to the femoral component (about its AP axis)");
    add("patella_ml_shift", "mm", "patella relative to the femoral component, + lateral");
    add("liftoff_medial", "1", "1 when the medial condyle carries no load while the lateral does");
    add("liftoff_lateral", "1", "1 when the lateral condyle carries no load while the medial does");
    // Body poses X_WB in the ground frame (for pictures and the ParaView export): the body
    // origin [mm] and the unit quaternion of R_WB (qw >= 0), p_W = R_WB p_B + p_WB.
    add("pose.<body>.x", "mm", "<body> origin, ground x", Per::Body);
    add("pose.<body>.y", "mm", "<body> origin, ground y", Per::Body);
    add("pose.<body>.z", "mm", "<body> origin, ground z", Per::Body);
    add("pose.<body>.qw", "1", "<body> orientation R_WB, quaternion w (>= 0)", Per::Body);
    add("pose.<body>.qx", "1", "<body> orientation R_WB, quaternion x", Per::Body);
    add("pose.<body>.qy", "1", "<body> orientation R_WB, quaternion y", Per::Body);
    add("pose.<body>.qz", "1", "<body> orientation R_WB, quaternion z", Per::Body);
    return e;
  }();
  return kEntries;
}

const char* const kBodies[] = {"femur", "patella", "tibia", "insert"};

std::string fill(std::string text, std::string_view placeholder, const std::string& value) {
  for (std::size_t at = text.find(placeholder); at != std::string::npos;
       at = text.find(placeholder, at + value.size()))
    text.replace(at, placeholder.size(), value);
  return text;
}

// True when `name` matches `pattern`: each <...> matches one non-empty part without dots
// (<k>: digits).
bool matches(std::string_view pattern, std::string_view name) {
  while (!pattern.empty()) {
    if (pattern.front() != '<') {
      if (name.empty() || name.front() != pattern.front()) return false;
      pattern.remove_prefix(1);
      name.remove_prefix(1);
      continue;
    }
    const std::size_t close = pattern.find('>');
    const bool digits = pattern.substr(0, close + 1) == "<k>";
    pattern.remove_prefix(close + 1);
    std::size_t n = 0;
    while (n < name.size() && name[n] != '.' &&
           (!digits || std::isdigit(static_cast<unsigned char>(name[n]))))
      ++n;
    if (n == 0) return false;
    name.remove_prefix(n);
  }
  return name.empty();
}

}  // namespace

const std::vector<ChannelInfo>& getOutputChannelCatalogue() {
  static const std::vector<ChannelInfo> kCatalogue = [] {
    std::vector<ChannelInfo> out;
    for (const Entry& e : getEntries()) out.push_back(e.info);
    return out;
  }();
  return kCatalogue;
}

const ChannelInfo* findOutputChannel(std::string_view name) {
  for (const ChannelInfo& c : getOutputChannelCatalogue())
    if (matches(c.name, name)) return &c;
  return nullptr;
}

std::string getOutputChannelUnit(std::string_view name) {
  const ChannelInfo* c = findOutputChannel(name);
  return c ? c->unit : std::string();
}

std::vector<ChannelInfo> listOutputChannels(const KneeModel& model) {
  const std::vector<Entry>& entries = getEntries();
  std::vector<ChannelInfo> out;
  // Entries [first, end) of kind `per`, for one instance.
  auto emit = [&](std::size_t first, std::size_t end, Per per,
                  std::initializer_list<std::pair<std::string_view, std::string>> values) {
    for (std::size_t k = first; k < end; ++k) {
      if (entries[k].per != per) continue;
      ChannelInfo c = entries[k].info;
      for (const auto& [placeholder, value] : values) {
        c.name = fill(c.name, placeholder, value);
        c.description = fill(c.description, placeholder, value);
      }
      out.push_back(std::move(c));
    }
  };
  for (std::size_t i = 0; i < entries.size();) {
    const Per per = entries[i].per;
    const bool ligaments = per == Per::Ligament || per == Per::Bundle;
    std::size_t end = i + 1;  // the group of entries repeated for the same instances
    while (end < entries.size() && per != Per::Run &&
           (entries[end].per == per ||
            (ligaments && (entries[end].per == Per::Ligament || entries[end].per == Per::Bundle))))
      ++end;
    if (per == Per::Run) {
      out.push_back(entries[i].info);
    } else if (per == Per::Pair) {
      for (const ContactPairModel& pair : model.contact_pairs)
        emit(i, end, Per::Pair, {{"<pair>", pair.name}});
    } else if (ligaments) {
      for (const LigamentModel& lig : model.ligaments) {
        emit(i, end, Per::Ligament, {{"<ligament>", lig.name}});
        for (std::size_t b = 0; b < lig.bundles.size(); ++b)
          emit(i, end, Per::Bundle, {{"<ligament>", lig.name}, {"<k>", std::to_string(b + 1)}});
      }
    } else {
      for (const char* body : kBodies) emit(i, end, Per::Body, {{"<body>", body}});
    }
    i = end;
  }
  return out;
}

}  // namespace tkasim
