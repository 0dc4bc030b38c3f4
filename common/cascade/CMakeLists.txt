# The cascade cores: one object per service with a step() (DESIGN rule 1), wired in-process
# by kite-fly and over DDS by the services.
kite_library(NAME kite_cascade
  SOURCES cascade_settings.cpp input_checks.cpp estimator_core.cpp planner_core.cpp guidance_core.cpp
          tracking_core.cpp tracking_watchdog.cpp
  DEPS kite_model kite_guard kite_estimation kite_planner kite_robust kite_mpc kite_tracking Eigen3::Eigen)

kite_test(NAME cascade_test SOURCES test/cascade_test.cpp DEPS kite_cascade LABELS unit)
kite_test(NAME guidance_core_test SOURCES test/guidance_core_test.cpp DEPS kite_cascade LABELS unit)
kite_test(NAME tracking_watchdog_test SOURCES test/tracking_watchdog_test.cpp DEPS kite_cascade
          LABELS unit)
kite_test(NAME tracking_ladder_test SOURCES test/tracking_ladder_test.cpp DEPS kite_cascade
          LABELS unit)
kite_test(NAME input_trust_test SOURCES test/input_trust_test.cpp DEPS kite_cascade LABELS unit)
kite_test(NAME ground_protection_test SOURCES test/ground_protection_test.cpp DEPS kite_cascade
          LABELS unit)
