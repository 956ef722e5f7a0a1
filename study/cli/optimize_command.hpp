// `tkasim optimize FILE.toml [-o FILE.h5] [--threads N] [--resume] [--overwrite] [--seed S]
// [--max-evaluations N] [--case-time-limit S] [--best-model FILE.toml] [--quiet]`: inverse
// design with NLopt toward target kinematic profiles (studies/README.md, "Optimisation files").
// Writes every evaluation to the results file as it happens, then the best design as a model
// file next to it and a summary of target against achieved. Ctrl-C stops the search and keeps
// what was found. Exit code 0 with a feasible best design, 1 without, 2 for bad input.
#pragma once

#include <CLI/CLI.hpp>

namespace tkasim::study::cli {

void addOptimizeCommand(CLI::App& app);

}  // namespace tkasim::study::cli
