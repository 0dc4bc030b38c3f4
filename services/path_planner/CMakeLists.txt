add_executable(kite-path_planner main.cpp)
target_link_libraries(kite-path_planner PRIVATE kite_svc kite_warnings)
