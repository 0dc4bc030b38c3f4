# kite_param: the declaration of a setting (key, unit, range; the default is the field's
# initialiser), header-only so that a library can declare its settings and the config can
# bind them without either linking the other.
add_library(kite_param INTERFACE)
target_include_directories(kite_param INTERFACE ${CMAKE_SOURCE_DIR}/common)
kite_test(NAME param_test SOURCES test/param_test.cpp DEPS kite_param LABELS unit)
