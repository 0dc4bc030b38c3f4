# Extra link dependencies of `kite-analyze mpc` (mpc_command.cpp): the guidance core and YAML.
target_link_libraries(kite-analyze PRIVATE kite_mpc kite_qp yaml-cpp)
