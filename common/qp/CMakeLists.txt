kite_library(NAME kite_qp SOURCES ipm_settings.cpp riccati_ipm.cpp DEPS Eigen3::Eigen)
kite_test(NAME qp_test SOURCES test/riccati_ipm_test.cpp DEPS kite_qp kite_stats LABELS unit TIMEOUT 120)
