# tests of study/
tkasim_add_test(sha256_test SOURCES sha256_test.cpp LIBS tkasim_study)
tkasim_add_test(study_spec_test SOURCES study_spec_test.cpp LIBS tkasim_study)
tkasim_add_test(results_file_test SOURCES results_file_test.cpp LIBS tkasim_study)
tkasim_add_test(case_runner_test SOURCES case_runner_test.cpp LIBS tkasim_study)
tkasim_add_test(resolved_study_test SOURCES resolved_study_test.cpp LIBS tkasim_study)
tkasim_add_test(study_runner_test SOURCES study_runner_test.cpp LIBS tkasim_study)
