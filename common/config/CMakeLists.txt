kite_library(NAME kite_config SOURCES config_reader.cpp host_addresses.cpp system_config.cpp
             DEPS yaml-cpp kite_param kite_dds_settings kite_hwlink kite_cascade kite_sim kite_estimation kite_planner
                  kite_tracking kite_mpc kite_robust kite_viewer_settings)
kite_test(NAME config_test SOURCES test/config_reader_test.cpp test/host_addresses_test.cpp
                                   test/system_config_test.cpp
          DEPS kite_config LABELS unit)
install(FILES ${CMAKE_SOURCE_DIR}/config/default.yaml DESTINATION share/kite_guidance/config)
