# benchmarks (Google Benchmark programs, not tests)
