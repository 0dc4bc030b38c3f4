# kite-monitor: observer of a running system (used by deploy/kite-run and tests/system).
add_executable(kite-monitor main.cpp)
target_link_libraries(kite-monitor PRIVATE kite_svc kite_stats nlohmann_json::nlohmann_json kite_warnings)
