add_executable(kite-sensor_acquisition main.cpp)
target_link_libraries(kite-sensor_acquisition PRIVATE kite_svc kite_warnings)
