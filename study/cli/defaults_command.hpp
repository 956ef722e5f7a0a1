// `tkasim defaults`: prints the complete default model, every parameter with its documentation,
// unit and range, as a valid model file.
#pragma once

#include <CLI/CLI.hpp>

namespace tkasim::study::cli {

void addDefaultsCommand(CLI::App& app);

}  // namespace tkasim::study::cli
