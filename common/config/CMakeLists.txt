# kite_config: the YAML reader (bounded input, errors all at once) and the generic binder of
# declared settings (param_binder.hpp); yaml-cpp and the header-only kite_param only, so a
# program or library can read a YAML file without linking the control stack.
kite_library(NAME kite_config SOURCES config_reader.cpp host_addresses.cpp DEPS yaml-cpp kite_param)
# kite_system_config: SystemConfig, every section of config/default.yaml, bound from the
# libraries' declarations; links the libraries whose validate() it calls.
kite_library(NAME kite_system_config SOURCES system_config.cpp
             DEPS kite_config kite_dds_settings kite_hwlink kite_cascade kite_sim kite_estimation
                  kite_planner kite_tracking kite_mpc kite_robust kite_viewer_settings)
kite_test(NAME config_reader_test SOURCES test/config_reader_test.cpp DEPS kite_config LABELS unit)
kite_test(NAME config_test SOURCES test/host_addresses_test.cpp test/system_config_test.cpp
          DEPS kite_system_config LABELS unit)
install(FILES ${CMAKE_SOURCE_DIR}/config/default.yaml DESTINATION share/kite_guidance/config)
