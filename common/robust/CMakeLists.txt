# Robustness analysis of the Smith-predictor tracking loop (paper section 2.2, appendix A).
kite_library(NAME kite_robust SOURCES robust_settings.cpp robust_analysis.cpp DEPS kite_param)
kite_test(NAME robust_test SOURCES test/robust_analysis_test.cpp DEPS kite_robust LABELS unit)
