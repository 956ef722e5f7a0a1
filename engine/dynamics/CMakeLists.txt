# sources of engine/dynamics
target_sources(tkasim_engine PRIVATE
  cvode_integrator.cpp
  dormand_prince.cpp
  integrator.cpp
)
