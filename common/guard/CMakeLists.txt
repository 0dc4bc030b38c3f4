# kite_guard: the stamp/sequence guard of every core's inputs (DESIGN rule 8, issue 13 item 4).
kite_library(NAME kite_guard SOURCES input_guard.cpp)
kite_test(NAME guard_test SOURCES test/input_guard_test.cpp DEPS kite_guard LABELS unit)
