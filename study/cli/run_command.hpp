// `tkasim run [MODEL.toml] [-o FILE.h5] [--time-limit S]`: one simulation, written as a study
// of one case (kind "run", case c0000). Without MODEL, the built-in default model.
#pragma once

#include <CLI/CLI.hpp>

namespace tkasim::study::cli {

void addRunCommand(CLI::App& app);

}  // namespace tkasim::study::cli
