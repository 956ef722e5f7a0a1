// `tkasim study STUDY.toml [--threads N] [--dry-run] [--resume] [--rerun-failed] [--overwrite]
// [--case-time-limit S] [-o FILE.h5]`: expands a sweep file and runs every case in parallel
// into one results file.
#pragma once

#include <CLI/CLI.hpp>

namespace tkasim::study::cli {

void addStudyCommand(CLI::App& app);

}  // namespace tkasim::study::cli
