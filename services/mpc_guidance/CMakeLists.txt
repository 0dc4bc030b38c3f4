add_executable(kite-mpc_guidance main.cpp)
target_link_libraries(kite-mpc_guidance PRIVATE kite_svc kite_warnings)
