add_executable(kite-kite_sim main.cpp)
target_link_libraries(kite-kite_sim PRIVATE kite_svc kite_warnings)
