#engine / statics : equilibrium systems R(x) = 0 and their Newton solver(no contact types).
tkasim_engine_library(statics DEPS common SOURCES newton_solver.cpp)
