target_sources(tkasim_engine PRIVATE
  activity.cpp
  flexion_controller.cpp
  initial_pose.cpp
  knee_measures.cpp
  knee_system.cpp
  run_result.cpp
  simulate.cpp
)
