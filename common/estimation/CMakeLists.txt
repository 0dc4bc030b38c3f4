# kite_estimation: state estimator (eq. 2) and online identifier of eq. (3a).
kite_library(NAME kite_estimation SOURCES estimation_settings.cpp state_estimator.cpp identifier.cpp
             DEPS kite_model Eigen3::Eigen)
kite_test(NAME estimation_test SOURCES test/state_estimator_test.cpp test/identifier_test.cpp test/gap_test.cpp
          DEPS kite_estimation LABELS unit)
# Separate binary: it replaces the global operator new to count allocations.
kite_test(NAME estimation_alloc_test SOURCES test/alloc_test.cpp DEPS kite_estimation
          LABELS unit)
# Against the physical plant, when common/sim is part of the tree.
if(EXISTS ${CMAKE_SOURCE_DIR}/common/sim/CMakeLists.txt)
  kite_test(NAME estimation_sim_test SOURCES test/sim_flight_test.cpp
            DEPS kite_estimation kite_sim LABELS unit)
endif()
