target_sources(tkasim_engine PRIVATE
  geometry_imports.cpp
  knee_model.cpp
  ligament.cpp
  model_config.cpp
  model_defaults.cpp
  model_registry.cpp
)
