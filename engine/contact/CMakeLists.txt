#engine / contact : the contact law and the pair kernel, on geometry types only.
tkasim_engine_library(
    contact DEPS common geometry SOURCES cloud_blocks.cpp contact_law.cpp contact_pair.cpp
    contact_pair_jacobian.cpp)
