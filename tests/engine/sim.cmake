# tests of engine/sim and the rigid-body equations
tkasim_add_test(rigid_body_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/rigid_body_test.cpp LIBS tkasim_engine)
tkasim_add_test(flexion_controller_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/flexion_controller_test.cpp LIBS tkasim_engine)
tkasim_add_test(knee_simulation_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/knee_simulation_test.cpp LIBS tkasim_engine)
tkasim_add_test(joint_coordinates_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/joint_coordinates_test.cpp LIBS tkasim_engine)
tkasim_add_test(activity_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/activity_test.cpp LIBS tkasim_engine)
# the stages of the equations of motion (engine/sim/knee_stages.hpp), one test file per stage
tkasim_add_test(knee_stages_test
                SOURCES ${CMAKE_CURRENT_LIST_DIR}/stages/body_motions_test.cpp
                        ${CMAKE_CURRENT_LIST_DIR}/stages/contact_forces_test.cpp
                        ${CMAKE_CURRENT_LIST_DIR}/stages/ligament_forces_test.cpp
                        ${CMAKE_CURRENT_LIST_DIR}/stages/muscle_forces_test.cpp
                        ${CMAKE_CURRENT_LIST_DIR}/stages/external_loads_test.cpp
                        ${CMAKE_CURRENT_LIST_DIR}/stages/state_derivative_test.cpp
                LIBS tkasim_engine)
tkasim_add_test(output_channels_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/output_channels_test.cpp
                LIBS tkasim_engine)
# the quasi-static solver (engine/sim/quasi_static.hpp)
tkasim_add_test(quasi_static_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/quasi_static_test.cpp
                LIBS tkasim_engine)
# the knee's Jacobian by stages (engine/sim/knee_jacobian.hpp), on default and DM bends
tkasim_add_test(knee_jacobian_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/knee_jacobian_test.cpp
                LIBS tkasim_engine)
# the quasi-static equilibrium's Jacobian by stages (engine/sim/knee_equilibrium.hpp)
tkasim_add_test(knee_equilibrium_jacobian_test
                SOURCES ${CMAKE_CURRENT_LIST_DIR}/knee_equilibrium_jacobian_test.cpp
                LIBS tkasim_engine)
