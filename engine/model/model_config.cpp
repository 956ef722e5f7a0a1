#include "engine/model/model_config.hpp"

#include <algorithm>
#include <limits>
#include <sstream>
#include <utility>

#include "engine/common/input_error.hpp"
#include "engine/common/key_suggestion.hpp"
#include "engine/common/toml_reader.hpp"
#include "engine/common/toml_writer.hpp"
#include "engine/model/geometry_imports.hpp"

namespace tkasim {
namespace {

// Rethrows an InputError of a value (no file, no line) at its place in the file.
template <class F>
auto atPlace(const std::string& file, int line, F&& read) {
  try {
    return read();
  } catch (const InputError& error) {
    if (!error.file().empty()) throw;
    throw InputError(error.message(), file, line, error.key());
  }
}

Vec3mm readVec(const toml::node& node, const std::string& key, const std::string& file) {
  const toml::array* a = node.as_array();
  const bool ok = a && a->size() == 3 && std::all_of(a->begin(), a->end(), [](const toml::node& n) {
                    return isNumber(n);
                  });
  if (!ok) throw InputError("expected an array of 3 numbers [x, y, z]", file, lineOf(node), key);
  return {toDouble(*a->get(0)), toDouble(*a->get(1)), toDouble(*a->get(2))};
}

std::vector<BundleParams> readBundles(const toml::node& node, const std::string& key,
                                      const std::string& file) {
  const toml::array* a = node.as_array();
  if (!a) throw InputError("expected an array of bundle tables", file, lineOf(node), key);
  std::vector<BundleParams> bundles;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::node& item = *a->get(i);
    const std::string item_key = key + "[" + std::to_string(i) + "]";
    const toml::table* t = item.as_table();
    if (!t) {
      throw InputError("expected a table { origin_mm, insertion_mm, stiffness_N }", file,
                       lineOf(item), item_key);
    }
    BundleParams b;
    bool has_origin = false, has_insertion = false, has_stiffness = false;
    for (const auto& [k, v] : *t) {
      const std::string name(k.str());
      if (name == "origin_mm") {
        b.origin_mm = readVec(v, item_key + ".origin_mm", file);
        has_origin = true;
      } else if (name == "insertion_mm") {
        b.insertion_mm = readVec(v, item_key + ".insertion_mm", file);
        has_insertion = true;
      } else if (name == "stiffness_N") {
        const FieldInfo& stiffness = bundleStiffnessField();
        const std::string stiffness_key = item_key + ".stiffness_N";
        if (!v.is_number()) {
          throw InputError("expected a number " + describeModelField(stiffness), file, lineOf(v),
                           stiffness_key);
        }
        b.stiffness_N = toDouble(v);
        atPlace(file, lineOf(v), [&] { checkModelValue(stiffness, b.stiffness_N, stiffness_key); });
        has_stiffness = true;
      } else {
        const std::vector<std::string> known = {"origin_mm", "insertion_mm", "stiffness_N"};
        throw InputError("unknown key in a bundle" + formatSuggestion(name, known) +
                             " (expected origin_mm, insertion_mm, stiffness_N)",
                         file, lineOf(v), item_key + "." + name);
      }
    }
    if (!has_origin || !has_insertion || !has_stiffness) {
      throw InputError("a bundle needs origin_mm, insertion_mm and stiffness_N", file, lineOf(item),
                       item_key);
    }
    bundles.push_back(b);
  }
  return bundles;
}

// The value of a node for a field, of the field's kind; unchecked against range and choices.
ModelValue convertNode(const toml::node& node, const FieldInfo& f, const std::string& key,
                       const std::string& file) {
  const auto fail = [&](const std::string& message) {
    throw InputError(message, file, lineOf(node), key);
  };
  switch (f.kind) {
    case FieldKind::Number:
      if (!isNumber(node)) fail("expected a number " + describeModelField(f));
      return toDouble(node);
    case FieldKind::Integer: {
      if (!node.is_integer()) fail("expected an integer " + describeModelField(f));
      const std::int64_t v = node.as_integer()->get();
      if (!(static_cast<double>(v) >= f.min && static_cast<double>(v) <= f.max)) {
        fail("value " + std::to_string(v) + " is out of range " + describeModelField(f));
      }
      return static_cast<int>(v);
    }
    case FieldKind::Boolean:
      if (!node.is_boolean()) fail("expected true or false");
      return node.as_boolean()->get();
    case FieldKind::Text:
      if (!node.is_string()) fail("expected a string " + describeModelField(f));
      return node.as_string()->get();
    case FieldKind::Vector3:
      return readVec(node, key, file);
    case FieldKind::Bundles:
      return readBundles(node, key, file);
  }
  throw InputError("unreadable value", file, lineOf(node), key);
}

ModelValue readNodeValue(const toml::node& node, const FieldInfo& f, const std::string& key,
                         const std::string& file) {
  ModelValue value = convertNode(node, f, key, file);
  atPlace(file, lineOf(node), [&] { checkModelValue(f, value, key); });
  return value;
}

void walkTable(const toml::table& table, const std::string& prefix, ModelParams& m,
               const std::string& file) {
  for (const auto& [k, node] : table) {
    const std::string key = prefix + std::string(k.str());
    if (key == "geometry") continue;  // imported geometry: geometry_imports.cpp
    if (const FieldInfo* f = findModelField(key)) {
      setModelValue(m, key, readNodeValue(node, *f, key, file));
    } else if (isModelSection(key) && node.is_table()) {
      walkTable(*node.as_table(), key + ".", m, file);
    } else if (isModelSection(key)) {
      throw InputError("expected a table (section) of parameters", file, lineOf(node), key);
    } else {
      throw InputError("unknown key: no model parameter has this name (see `tkasim defaults`)" +
                           formatSuggestion(key, listModelKeysNear(key, &m)),
                       file, lineOf(node), key);
    }
  }
}

// New named entries (ligaments, contact pairs) come into being with default values.
template <class Entries>
void createEntries(const toml::table& table, const char* map, const char* what, Entries& entries,
                   const std::string& file) {
  const toml::table* section = table[map].as_table();
  if (section == nullptr) return;
  for (const auto& [k, v] : *section) {
    if (!v.is_table()) continue;
    const std::string name(k.str());
    if (!isModelEntryName(name)) {
      throw InputError(std::string("a ") + what +
                           " name is letters, digits, '_' and '-' (it is part of key paths)",
                       file, static_cast<int>(k.source().begin.line),
                       std::string(map) + "." + name);
    }
    entries.try_emplace(name);
  }
}

// The line of a key path in a table: of its value, or else of the deepest table on its way (the
// section the key belongs in); 0 when the table has none of it.
int findKeyLine(const toml::table& table, std::string_view key) {
  const toml::table* at = &table;
  int line = 0;
  while (at != nullptr && !key.empty()) {
    const std::size_t dot = key.find('.');
    const toml::node* node = at->get(key.substr(0, dot));
    if (node == nullptr) break;
    line = lineOf(*node);
    at = node->as_table();
    key = dot == std::string_view::npos ? std::string_view() : key.substr(dot + 1);
  }
  return line;
}

}  // namespace

ModelConfig defaultModelConfig(const std::string& ligament_set) {
  ModelParams m;
  m.ligament_set = ligament_set;
  m.ligaments = defaultLigaments(ligament_set);
  m.contact = defaultContactPairs();
  return m;
}

void validateModelConfig(const ModelConfig& m, const std::string& file) {
  for (const auto& [name, lig] : m.ligaments) {
    if (lig.enabled && lig.bundles.empty())
      throw InputError("an enabled ligament needs at least one bundle", file, 0,
                       "ligaments." + name + ".bundles");
    if (lig.origin_body == lig.insertion_body)
      throw InputError("origin and insertion are on the same body", file, 0, "ligaments." + name);
  }
  const auto& a = m.activity;
  // The defaults (5 -> 120 deg) are a bend's: a rise sets both ends (e.g. 55 -> 0 deg).
  const auto flexions = [&](const char* example) {
    return " (here start_flexion_deg = " + formatTomlFloat(a.start_flexion_deg) +
           ", end_flexion_deg = " + formatTomlFloat(a.end_flexion_deg) + "; e.g. " + example + ")";
  };
  if (a.kind == "deep_knee_bend" && !(a.end_flexion_deg > a.start_flexion_deg))
    throw InputError("a deep knee bend needs end_flexion_deg > start_flexion_deg" +
                         flexions("5 and 120, the defaults"),
                     file, 0, "activity.end_flexion_deg");
  if (a.kind == "rise" && !(a.end_flexion_deg < a.start_flexion_deg))
    throw InputError("a rise needs end_flexion_deg < start_flexion_deg" +
                         flexions("55 and 0: the defaults, 5 and 120, are a bend's"),
                     file, 0, "activity.end_flexion_deg");
  // A passive flexion: why each of its settings must be as it is, by key (first failing wins).
  const std::pair<bool, std::pair<const char*, std::string>> passiveRules[] = {
      {a.end_flexion_deg > a.start_flexion_deg,
       {"activity.end_flexion_deg", "a passive flexion needs end_flexion_deg > start_flexion_deg" +
                                        flexions("0 and 90, OpenSim-JAM's passive flexion")}},
      {a.start_pose == "seated",
       {"activity.start_pose",
        "a passive flexion starts seated and settles in the hold (start_pose = \"seated\", as "
        "OpenSim-JAM's): the equilibrium start solves for the quadriceps force, which a passive "
        "flexion holds at passive_muscle_activation"}}};
  if (a.kind == "passive_flexion")
    for (const auto& [ok, why] : passiveRules)
      if (!ok) throw InputError(why.second, file, 0, why.first);
  if (a.tibia_axial == "free" && a.solver != "dynamic")
    throw InputError(
        "a free tibia (tibia_axial = \"free\") needs the dynamic solver: the "
        "quasi-static one holds the tibia as prescribed",
        file, 0, "activity.tibia_axial");
  if (m.muscles.hamstrings_model == "hill") {
    const std::pair<const char*, const HillMuscleParams*> heads[] = {
        {"bflh", &m.muscles.bflh},
        {"bfsh", &m.muscles.bfsh},
        {"semimem", &m.muscles.semimem},
        {"semiten", &m.muscles.semiten}};
    for (const auto& [name, h] : heads) {
      const std::string key = std::string("muscles.") + name + ".";
      if (!(h->max_isometric_force_N > 0))
        throw InputError(
            "a Hill head needs max_isometric_force_N > 0 (hamstrings_model = \"hill\")", file, 0,
            key + "max_isometric_force_N");
      if (!(h->optimal_fiber_length_mm > 0))
        throw InputError(
            "a Hill head needs optimal_fiber_length_mm > 0 (hamstrings_model = \"hill\")", file, 0,
            key + "optimal_fiber_length_mm");
      if (h->origin_mm == h->insertion_mm)
        throw InputError("a Hill head's origin and insertion coincide", file, 0,
                         key + "insertion_mm");
    }
  }
  for (const auto& [name, pair] : m.contact) {
    if (pair.cloud.empty() || pair.surface.empty())
      throw InputError("a contact pair needs a cloud and a surface", file, 0, "contact." + name);
  }
}

ModelConfig parseModelTable(const toml::table& table, const std::string& file) {
  ModelConfig m = parseModelTableUnchecked(table, file);
  try {
    validateModelConfig(m, file);
  } catch (const InputError& error) {  // at the line of its key, or of the key's section
    throw InputError(error.message(), file, findKeyLine(table, error.key()), error.key());
  }
  return m;
}

ModelConfig parseModelTableUnchecked(const toml::table& table, const std::string& file) {
  std::string set = "ps";
  if (const toml::node* n = table.get("ligament_set")) {
    if (!n->is_string() || (*n->value<std::string>() != "ps" && *n->value<std::string>() != "pcr"))
      throw InputError("expected \"ps\" or \"pcr\"", file, lineOf(*n), "ligament_set");
    set = *n->value<std::string>();
  }
  ModelParams m = defaultModelConfig(set);
  createEntries(table, "ligaments", "ligament", m.ligaments, file);
  createEntries(table, "contact", "contact pair", m.contact, file);
  walkTable(table, "", m, file);
  if (const toml::node* g = table.get("geometry")) {
    if (!g->is_table()) throw InputError("expected a table", file, lineOf(*g), "geometry");
    m.geometry = parseGeometryImports(*g->as_table(), file);
  }
  return m;
}

ModelConfig parseModelText(std::string_view text, const std::string& file) {
  return parseModelTable(parseTomlText(text, file), file);
}

ModelConfig loadModelFile(const std::string& path) {
  return parseModelText(readInputFile(path, "model file"), path);
}

ModelValue toModelValue(std::string_view key, const toml::node& value) {
  const std::string path(key);
  const FieldInfo* f = findModelField(key);
  if (!f) throw InputError("unknown key: no model parameter has this name", "", 0, path);
  try {
    return readNodeValue(value, *f, path, "");
  } catch (const InputError& error) {  // the value's place is the caller's to name
    throw InputError(error.message(), "", 0, error.key());
  }
}

std::string formatModelToml(const ModelConfig& config, bool withComments) {
  struct Line {
    std::string section;  // the section header's key path, TOML-quoted where needed
    std::string text;
  };
  std::vector<Line> lines;
  forEachModelValue(config, [&](const ModelField& field, const ModelValue& value) {
    Line line;
    for (const std::string& part : field.section) {
      if (!line.section.empty()) line.section += '.';
      line.section += formatTomlKey(part);
    }
    if (withComments) {
      line.text.append("# ").append(field.info->doc).append(" ");
      line.text.append(describeModelField(*field.info)).append("\n");
    }
    line.text.append(formatTomlKey(field.name)).append(" = ").append(formatModelValue(value));
    line.text += '\n';
    lines.push_back(std::move(line));
  });
  // TOML needs each table's keys together: group by section, sections in order of appearance.
  std::vector<std::string> order;
  for (const Line& line : lines) {
    if (std::find(order.begin(), order.end(), line.section) == order.end()) {
      order.push_back(line.section);
    }
  }
  std::stable_sort(lines.begin(), lines.end(), [&](const Line& a, const Line& b) {
    return std::find(order.begin(), order.end(), a.section) <
           std::find(order.begin(), order.end(), b.section);
  });
  std::ostringstream out;
  if (withComments) {
    out << "# tkasim model: every parameter with its default. A model file lists only what\n"
           "# differs. Units are in the key names and comments (mm, deg, N, s, MPa).\n";
  }
  std::string section = "\x01";
  for (const Line& line : lines) {
    if (line.section != section) {
      if (!line.section.empty()) out << "\n[" << line.section << "]\n";
      section = line.section;
    }
    out << line.text;
  }
  out << formatGeometryImports(config.geometry);
  return out.str();
}

}  // namespace tkasim
