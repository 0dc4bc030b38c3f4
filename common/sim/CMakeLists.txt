kite_library(NAME kite_sim SOURCES sim_settings.cpp wind.cpp kite_plant.cpp command_hold.cpp DEPS kite_model Eigen3::Eigen)
kite_test(NAME sim_test SOURCES test/plant_test.cpp DEPS kite_sim yaml-cpp LABELS unit)
kite_test(NAME command_hold_test SOURCES test/command_hold_test.cpp DEPS kite_sim LABELS unit)

# Quick figures run (not a test): r(t) over the paper scenario with a test-local pilot,
# and the cost of one integration sub-step.
add_executable(kite-sim-check demo/sim_check.cpp)
target_link_libraries(kite-sim-check PRIVATE kite_sim yaml-cpp kite_warnings)
