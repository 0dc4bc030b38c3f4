# kite-mcap: inspect, decode, export, recover and validate MCAP recordings.
if(TARGET kite_mcap)
  add_executable(kite-mcap main.cpp)
  target_link_libraries(kite-mcap PRIVATE kite_mcap CLI11::CLI11 nlohmann_json::nlohmann_json kite_warnings)
endif()
