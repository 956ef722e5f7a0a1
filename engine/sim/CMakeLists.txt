# engine/sim: the stages of the equations of motion, the dynamic and quasi-static solvers, activities, initial
# pose, output channels and measures, and simulate().
tkasim_engine_library(sim DEPS common geometry contact dynamics statics model SOURCES
  activity.cpp
  body_motions.cpp
  contact_forces.cpp
  external_loads.cpp
  flexion_controller.cpp
  initial_pose.cpp
  knee_equilibrium.cpp
  knee_jacobian.cpp
  knee_control.cpp
  knee_data.cpp
  knee_loads.cpp
  knee_measures.cpp
  knee_state.cpp
  knee_system.cpp
  ligament_forces.cpp
  muscle_forces.cpp
  output_channels.cpp
  quasi_static.cpp
  run_result.cpp
  simulate.cpp
  state_derivative.cpp
)
