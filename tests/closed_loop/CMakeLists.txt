# Closed-loop tests of the whole cascade in one process (no processes started: label unit).
if(TARGET kite_fly_lib)
  kite_test(NAME closed_loop_test SOURCES closed_loop_test.cpp DEPS kite_fly_lib LABELS unit)
endif()
