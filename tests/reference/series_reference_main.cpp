// series_reference: runs the reference cases (series_reference.hpp) and writes or checks their
// fingerprints.
//   series_reference --write FILE    runs every case, writes FILE (the reference)
//   series_reference --check FILE    runs every case, compares with FILE; exit 1 on a mismatch
//   options: --threads N (cases run in parallel, default 2), --only ID[,ID...] (a subset),
//            --jacobian analytic|difference_quotient (every case's integrator.jacobian, to
//            compare the two: tests/bench/README.md)
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "engine/sim/simulate.hpp"
#include "tests/reference/series_reference.hpp"

using namespace tkasim;

int main(int argc, char** argv) {
  std::string write, check;
  std::set<std::string> only;
  int threads = 2;
  std::string jacobian;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--write" && i + 1 < argc) {
      write = argv[++i];
    } else if (a == "--check" && i + 1 < argc) {
      check = argv[++i];
    } else if (a == "--threads" && i + 1 < argc) {
      threads = std::stoi(argv[++i]);
    } else if (a == "--jacobian" && i + 1 < argc &&
               (std::strcmp(argv[i + 1], "analytic") == 0 ||
                std::strcmp(argv[i + 1], "difference_quotient") == 0)) {
      jacobian = argv[++i];
    } else if (a == "--only" && i + 1 < argc) {
      std::istringstream ids(argv[++i]);
      for (std::string id; std::getline(ids, id, ',');) only.insert(id);
    } else {
      std::fprintf(stderr,
                   "usage: series_reference (--write FILE | --check FILE) [--threads N] "
                   "[--only ID,...] [--jacobian analytic|difference_quotient]\n");
      return 2;
    }
  }
  if (write.empty() == check.empty()) {
    std::fprintf(stderr, "series_reference: give one of --write FILE, --check FILE\n");
    return 2;
  }
  std::vector<reference::ReferenceCase> cases = reference::listReferenceCases(TKASIM_SOURCE_DIR);
  if (!only.empty())
    std::erase_if(cases, [&](const reference::ReferenceCase& c) { return !only.count(c.id); });
  std::vector<reference::SeriesFingerprint> prints(cases.size());
  if (!jacobian.empty())
    for (reference::ReferenceCase& c : cases) c.config.integrator.jacobian = jacobian;
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  tbb::parallel_for(std::size_t(0), cases.size(), [&](std::size_t k) {
    prints[k] = reference::calcFingerprint(simulate(cases[k].config));
  });
  if (!write.empty()) {
    std::ofstream out(write);
    out << "# Series fingerprints of the shipped runs (tests/reference/series_reference.hpp).\n"
           "# Regenerate after a deliberate change of behaviour:\n"
           "#   build/tests/reference/series_reference --write "
           "tests/reference/series_references.txt\n"
           "# id status samples rhs_evaluations steps fnv1a64 figures...\n";
    for (std::size_t k = 0; k < cases.size(); ++k)
      out << reference::formatReferenceLine(cases[k].id, prints[k]) << '\n';
    std::printf("series_reference: %zu cases written to %s\n", cases.size(), write.c_str());
    return out ? 0 : 1;
  }
  const auto references = reference::readReferenceFile(check);
  int mismatches = 0;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const auto it = references.find(cases[k].id);
    if (it == references.end()) {
      std::printf("%s: not in %s\n", cases[k].id.c_str(), check.c_str());
      ++mismatches;
      continue;
    }
    const std::vector<std::string> why = reference::compareFingerprints(it->second, prints[k]);
    if (why.empty()) continue;
    ++mismatches;
    std::printf("%s:\n", cases[k].id.c_str());
    for (const std::string& w : why) std::printf("  %s\n", w.c_str());
  }
  std::printf("series_reference: %zu cases, %d differ from %s\n", cases.size(), mismatches,
              check.c_str());
  return mismatches == 0 ? 0 : 1;
}
