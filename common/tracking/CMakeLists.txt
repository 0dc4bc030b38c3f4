# Smith-predictor heading tracking loop (paper eq. 4-6).
kite_library(NAME kite_tracking SOURCES smith_settings.cpp smith_predictor.cpp hold_plan.cpp DEPS kite_model kite_param)
kite_test(NAME tracking_test SOURCES test/smith_predictor_test.cpp DEPS kite_tracking LABELS unit)
kite_test(NAME hold_plan_test SOURCES test/hold_plan_test.cpp DEPS kite_tracking LABELS unit)
