// main() of every benchmark program (linked by tkasim_add_benchmark): Google Benchmark's, after
// the allocator setting tkasim's own main() makes (engine/common/allocator_tuning.hpp), so that
// benchmarks time what the command line runs.
#include <benchmark/benchmark.h>

#include "engine/common/allocator_tuning.hpp"

int main(int argc, char** argv) {
  tkasim::keepFreedMemoryInProcess();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
