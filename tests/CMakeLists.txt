add_subdirectory(support)
add_subdirectory(engine)
add_subdirectory(study)
add_subdirectory(bench)
