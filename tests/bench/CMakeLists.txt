# benchmarks (Google Benchmark programs, not tests)
tkasim_add_benchmark(contact_bench SOURCES contact_bench.cpp LIBS tkasim_engine tkasim_test_support)
tkasim_add_benchmark(knee_bench SOURCES knee_bench.cpp LIBS tkasim_engine)
tkasim_add_benchmark(results_writer_bench SOURCES results_writer_bench.cpp LIBS tkasim_study)
