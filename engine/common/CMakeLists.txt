target_sources(tkasim_engine PRIVATE input_error.cpp allocator_tuning.cpp)
