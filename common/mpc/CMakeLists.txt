# Path-following guidance: delay compensation and the MPC of paper eq. (10).
kite_library(NAME kite_mpc
  SOURCES mpc_settings.cpp delay_predictor.cpp reference_search.cpp path_following_mpc.cpp
          default_solver.cpp
  DEPS kite_model kite_qp kite_param Eigen3::Eigen)

kite_test(NAME mpc_test
  SOURCES test/delay_predictor_test.cpp test/reference_search_test.cpp test/mpc_test.cpp
  DEPS kite_mpc kite_planner LABELS unit)
