add_executable(kite-estimator main.cpp)
target_link_libraries(kite-estimator PRIVATE kite_svc kite_warnings)
