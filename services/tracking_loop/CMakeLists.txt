add_executable(kite-tracking_loop main.cpp)
target_link_libraries(kite-tracking_loop PRIVATE kite_svc kite_warnings)
