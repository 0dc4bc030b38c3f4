# Figure-of-eight reference path planner (paper section 2.1, 3.2); reference_path.hpp is the
# contract with the MPC.
kite_library(NAME kite_planner SOURCES planner_settings.cpp figure_eight.cpp DEPS kite_model kite_param)
kite_test(NAME planner_test SOURCES test/figure_eight_test.cpp DEPS kite_planner LABELS unit)
