target_sources(tkasim_engine PRIVATE
  geometry_imports.cpp
  cylinder_wrap.cpp
  knee_model.cpp
  ligament.cpp
  model_config.cpp
  model_defaults.cpp
  model_registry.cpp
)
