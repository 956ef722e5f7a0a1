# engine/model: parameters and their files, the SI KneeModel and its builder (the only user of
# engine/design and the CAD importers), force element laws (ligaments, muscles, wraps).
tkasim_engine_library(model DEPS common geometry contact dynamics PRIVATE_DEPS design SOURCES
  geometry_imports.cpp
  cylinder_wrap.cpp
  knee_model.cpp
  knee_model_builder.cpp
  ligament.cpp
  muscle.cpp
  muscle_curves.cpp
  muscle_hill.cpp
  model_config.cpp
  model_defaults.cpp
  model_registry.cpp
  LIBS PUBLIC tomlplusplus::tomlplusplus
)
