# sources of engine/dynamics
target_sources(tkasim_engine PRIVATE
  rigid_body.cpp
  cvode_integrator.cpp
  dormand_prince.cpp
  integrator.cpp
)
