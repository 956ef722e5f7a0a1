# tests of study/distributed: shards, merge, the MPI case messages and MPI studies
tkasim_add_test(shard_merge_test SOURCES shard_merge_test.cpp LIBS tkasim_study)
target_include_directories(shard_merge_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/study)
tkasim_add_test(case_message_test SOURCES case_message_test.cpp LIBS tkasim_study)
target_include_directories(case_message_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/study)
# The built tkasim (and mpirun in a build with MPI) on a study of real simulations. One ctest
# test for the whole suite, so that its single-process reference file is computed once.
add_executable(distributed_cli_test distributed_cli_test.cpp)
target_link_libraries(distributed_cli_test PRIVATE tkasim_study GTest::gtest GTest::gtest_main)
target_include_directories(distributed_cli_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/study)
target_compile_definitions(distributed_cli_test PRIVATE
  TKASIM_BINARY_DIR="${CMAKE_BINARY_DIR}" TKASIM_EXECUTABLE="$<TARGET_FILE:tkasim>"
  TKASIM_MPI=$<BOOL:${TKASIM_MPI}>)
add_dependencies(distributed_cli_test tkasim)
add_test(NAME distributed_cli_test COMMAND distributed_cli_test)
math(EXPR distributed_cli_timeout_s "900 * ${TKASIM_TEST_TIMEOUT_SCALE}")
set_tests_properties(distributed_cli_test PROPERTIES TIMEOUT ${distributed_cli_timeout_s}
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
