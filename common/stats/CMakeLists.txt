# kite_stats: the project's one percentile rule (nearest rank), header-only, with its Python
# twin percentile.py; stats_test checks both on the same data.
add_library(kite_stats INTERFACE)
target_include_directories(kite_stats INTERFACE ${CMAKE_SOURCE_DIR}/common)
kite_test(NAME stats_test SOURCES test/percentile_test.cpp DEPS kite_stats LABELS unit)
