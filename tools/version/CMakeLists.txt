add_executable(kite-version main.cpp)
target_link_libraries(kite-version PRIVATE kite_service kite_warnings)
