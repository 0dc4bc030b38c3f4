# kite_svc: what every service shell shares (DDS <-> cascade message conversion, health
# reporting with cycle-time statistics, real-time and DDS command-line options, the core
# settings taken from the system config). Never linked by a core library.
add_library(kite_svc STATIC convert.cpp health.cpp runtime.cpp core_settings.cpp ownership.cpp)
target_include_directories(kite_svc PUBLIC ${CMAKE_SOURCE_DIR}/services)
target_link_libraries(kite_svc PUBLIC kite_dds kite_cascade kite_service kite_config kite_sim
                      kite_hwlink kite_hwlink_convert kite_standby spdlog::spdlog CLI11::CLI11 PRIVATE kite_warnings)
