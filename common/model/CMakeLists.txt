kite_library(NAME kite_model SOURCES kinematics.cpp DEPS Eigen3::Eigen)
kite_test(NAME model_test SOURCES test/kinematics_test.cpp DEPS kite_model)
