// The complete, resolved parameter set of one model (design, subject, ligaments, muscles,
// controller, contact pairs, activity, integrator, output), and its TOML form.
//
// Every parameter has a key path (for example "design.femur.medial.distal_radius_mm"), a unit,
// a default, an allowed range and a one-line documentation; model files list only what differs
// from the defaults. Units at the file boundary are mm, degrees, N, s, MPa (see units.hpp).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "engine/model/model_params.hpp"

namespace tkasim {

using ModelConfig = ModelParams;

// The built-in default model (posterior-stabilised fixed-bearing design, 75 kg, 1.75 m subject,
// deep knee bend).
ModelConfig defaultModelConfig();

// Reads a model from a parsed TOML table whose keys override the defaults.
// source_name is the file name used in messages. Throws InputError naming file, line and key
// for an unknown key, a wrong type, an out-of-range value or an inconsistent model.
ModelConfig parseModelTable(const toml::table& table, const std::string& source_name);
// Parses a file (TOML syntax errors are reported with their line) and calls parseModelTable.
ModelConfig loadModelFile(const std::string& path);
// Parses TOML text (source_name for messages).
ModelConfig parseModelText(std::string_view text, const std::string& source_name);

// The complete model as TOML. With comments: each key is preceded by its documentation,
// unit and range, as `tkasim defaults` prints it. Without: canonical text used for hashing.
// The output parses back to the same model.
std::string formatModelToml(const ModelConfig& config, bool with_comments);

// True when key_path names a model parameter (a leaf, e.g. "design.post.ap_mm").
bool isModelKey(std::string_view key_path);
// Checks one value for a key path (type and range); throws InputError(message, "", 0, key_path).
void checkModelValue(std::string_view key_path, const toml::node& value);
// All parameter key paths, in the order `tkasim defaults` prints them.
std::vector<std::string> listModelKeys();

}  // namespace tkasim
