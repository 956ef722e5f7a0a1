target_sources(tkasim_engine PRIVATE input_error.cpp)
