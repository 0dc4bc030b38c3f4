# The wind-envelope tests of issue 15 (in process, kite-fly's Flight: no processes, no DDS, no
# namespace needed). Label envelope: not integration, so they run in the unit stage of
# tests/run-all.sh (ctest -LE integration); `ctest -L envelope` runs them alone.
if(TARGET kite_fly_lib)
  kite_test(NAME envelope_test SOURCES envelope_test.cpp DEPS kite_fly_lib LABELS envelope)
endif()
