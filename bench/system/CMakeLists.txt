# bench/system: the nominal 10-minute run (nominal_run.sh), the lever comparison
# (levers.py) and a wake-up probe of the machine itself (kite-bench-wakeup).
add_executable(kite-bench-wakeup wakeup_probe.cpp)
target_link_libraries(kite-bench-wakeup PRIVATE kite_stats Threads::Threads CLI11::CLI11 kite_warnings)
