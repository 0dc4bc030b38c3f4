# Extra link dependencies of `kite-analyze mpc` (mpc_command.cpp): the guidance core and the
# bounded YAML reading of the config library.
target_link_libraries(kite-analyze PRIVATE kite_mpc kite_qp kite_config yaml-cpp)
