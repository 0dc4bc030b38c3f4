# kite-swap-dds: the DDS part of deploy/kite-swap (a checked hand-over between two instances
# of a service, docs/services.md "Standby and swap").
add_executable(kite-swap-dds main.cpp)
target_link_libraries(kite-swap-dds PRIVATE kite_svc nlohmann_json::nlohmann_json kite_warnings)
install(TARGETS kite-swap-dds RUNTIME DESTINATION bin)
