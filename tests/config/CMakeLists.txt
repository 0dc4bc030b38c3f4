# Process-level tests of the configuration path and of the common service main: each bad
# configuration must exit with code 2 and name the culprit key; the lifecycle must map
# stop and failure to the documented exit codes.
if(NOT KITE_BUILD_TESTS)
  return()
endif()

add_executable(kite-service-probe probe.cpp)
target_link_libraries(kite-service-probe PRIVATE kite_service kite_warnings)
set_target_properties(kite-service-probe PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

set(_expect ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.sh)
set(_data ${CMAKE_CURRENT_SOURCE_DIR}/data)

# kite_cli_test(NAME RC "REGEX;REGEX" ARGS...): kite-version ARGS exits RC, output matches.
function(kite_cli_test name rc regexes)
  add_test(NAME config_cli.${name}
           COMMAND bash ${_expect} ${rc} ${regexes} -- $<TARGET_FILE:kite-version> ${ARGN})
  set_tests_properties(config_cli.${name} PROPERTIES LABELS integration TIMEOUT 60)
endfunction()

kite_cli_test(missing_file 2 "--config = /nonexistent/kite.yaml: config file not found"
              --config /nonexistent/kite.yaml)
kite_cli_test(wrong_type 2 "mpc\\.horizon = thirty: expected an integer, allowed \\[1, 128\\] steps"
              --config ${_data}/wrong_type.yaml)
kite_cli_test(out_of_range 2 "mpc\\.horizon = 500: out of range, allowed \\[1, 128\\] steps"
              --config ${_data}/out_of_range.yaml)
kite_cli_test(unknown_key 2 "mpc\\.horizn = 31: unknown key \\(did you mean 'mpc\\.horizon'\\?\\)"
              --config ${_data}/unknown_key.yaml)
kite_cli_test(non_finite 2 "timing\\.ts_s = \\.nan: not a finite number"
              --config ${_data}/non_finite.yaml)
kite_cli_test(malformed_yaml 2 "malformed.yaml: malformed YAML"
              --config ${_data}/malformed.yaml)
kite_cli_test(set_wrong_type 2 "mpc\\.horizon = 3\\.5: expected an integer.*\\(from --set\\)"
              --set mpc.horizon=3.5)
kite_cli_test(set_out_of_range 2 "robust\\.be_rad = 4: out of range, allowed \\(0, 3\\.14159[0-9]*\\) rad"
              --set robust.be_rad=4)
kite_cli_test(set_unknown_key 2 "mpc\\.nosuch = 1: unknown key \\(from --set\\)"
              --set mpc.nosuch=1)
kite_cli_test(all_errors_listed 2 "3 errors;mpc\\.horizon = 0;mpc\\.q_diag = \\[1\\];timing\\.bogus"
              --set mpc.horizon=0 --set mpc.q_diag=[1] --set timing.bogus=1)
kite_cli_test(bad_option 2 "--bogus" --bogus)
kite_cli_test(default_ok 0 "^kite_guidance [0-9]+\\.[0-9]+\\.[0-9]+;mpc\\.horizon: 30$;mpc\\.q_diag: \\[1, 2\\]")
kite_cli_test(set_ok 0 "mpc\\.horizon: 40  # --set;mpc\\.q_diag: \\[3, 4\\]"
              --set mpc.horizon=40 --set "mpc.q_diag=[3, 4]")
kite_cli_test(overlay_ok 0 "^mpc\\.horizon: 45$;^mpc\\.lm_rad: 2\\.5$" --overlay ${_data}/overlay.yaml)
kite_cli_test(overlay_missing 2 "--overlay = /nonexistent/scenario.yaml: config file not found"
              --overlay /nonexistent/scenario.yaml)
kite_cli_test(overlay_unknown_key 2 "mpc\\.horizn = 31: unknown key"
              --overlay ${_data}/unknown_key.yaml)
kite_cli_test(check_config 0 "^robust\\.be_rad: 0\\.8$" --check-config)
kite_cli_test(help 0 "--set KEY=VALUE;Exit codes: 0 clean stop, 1 runtime failure, 2 bad" --help)
kite_cli_test(version 0 "^kite-version [0-9]+\\.[0-9]+\\.[0-9]+" --version)

# Hostile input (issue 12): each is refused with exit 2 and the file named, at once.
kite_cli_test(recursive_anchor 2 "recursive_anchor\\.yaml: line 2, column 29: alias inside its own anchor"
              --config ${_data}/recursive_anchor.yaml)
kite_cli_test(alias_bomb 2 "alias_bomb\\.yaml: line [0-9]+, column [0-9]+: more than 100000 nodes"
              --overlay ${_data}/alias_bomb.yaml)
kite_cli_test(set_recursive 2 "mpc\\.horizon = &a \\[\\*a\\]: value is not valid: .*own anchor.*\\(from --set\\)"
              "--set" "mpc.horizon=&a [*a]")
# A scenario with three errors: three lines, each naming the overlay (not default.yaml).
kite_cli_test(overlay_three_errors 2
              "invalid configuration .*default\\.yaml \\+ .*three_errors\\.yaml .3 errors.;mpc\\.horizon = 500: out of range.*.in .*/three_errors\\.yaml.;mpc\\.lm_rad = 9: out of range.*.in .*/three_errors\\.yaml.;robust\\.be_rad = -1: out of range.*.in .*/three_errors\\.yaml."
              --overlay ${_data}/three_errors.yaml)
# Errors of every file at once: a missing overlay does not hide the other overlay's error.
kite_cli_test(errors_of_every_file 2
              "--overlay = /nonexistent/a\\.yaml: config file not found;mpc\\.horizn = 31: unknown key.*.in .*unknown_key\\.yaml."
              --overlay /nonexistent/a.yaml --overlay ${_data}/unknown_key.yaml)
# kite_hostile_test(NAME KIND OPTION COMMAND...): hostile_input.sh makes the input.
function(kite_hostile_test name kind option)
  add_test(NAME config_hostile.${name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hostile_input.sh ${kind} ${option} -- ${ARGN})
  set_tests_properties(config_hostile.${name} PROPERTIES LABELS integration TIMEOUT 30)
endfunction()
foreach(kind deep fifo big dir zero)
  kite_hostile_test(${kind} ${kind} --config $<TARGET_FILE:kite-version>)
endforeach()
kite_hostile_test(overlay_fifo fifo --overlay $<TARGET_FILE:kite-version>)
if(TARGET kite-fly)
  foreach(kind deep fifo zero)
    kite_hostile_test(kite_fly_${kind} ${kind} --scenario $<TARGET_FILE:kite-fly> --out
                      ${CMAKE_CURRENT_BINARY_DIR}/hostile_fly)
  endforeach()
  add_test(NAME config_hostile.kite_fly_alias_bomb
           COMMAND bash ${_expect} 2 "alias_bomb\\.yaml: line [0-9]+, column [0-9]+: more than 100000 nodes"
                   -- $<TARGET_FILE:kite-fly> --scenario ${_data}/alias_bomb.yaml --out
                   ${CMAKE_CURRENT_BINARY_DIR}/hostile_fly)
  add_test(NAME config_hostile.kite_fly_three_errors
           COMMAND bash ${_expect} 2 "mpc\\.horizon = 500.*three_errors\\.yaml"
                   "mpc\\.lm_rad = 9.*three_errors\\.yaml" "robust\\.be_rad = -1.*three_errors\\.yaml"
                   -- $<TARGET_FILE:kite-fly> --scenario ${_data}/three_errors.yaml --out
                   ${CMAKE_CURRENT_BINARY_DIR}/hostile_fly)
  set_tests_properties(config_hostile.kite_fly_alias_bomb config_hostile.kite_fly_three_errors
                       PROPERTIES LABELS integration TIMEOUT 30)
endif()

# Lifecycle of run_service through the probe node.
function(kite_probe_test name rc regexes)
  add_test(NAME service_lifecycle.${name}
           COMMAND bash ${_expect} ${rc} ${regexes} -- $<TARGET_FILE:kite-service-probe> ${ARGN})
  set_tests_properties(service_lifecycle.${name} PROPERTIES LABELS integration TIMEOUT 60)
endfunction()
kite_probe_test(finishes 0 "probe deactivated after 3 steps" --steps 3)
kite_probe_test(configure_fails 1 "configure failed: probe asked to fail in configure"
                --fail-at configure)
kite_probe_test(activate_fails 1 "activate failed" --fail-at activate)
kite_probe_test(step_fails 1 "step failed;probe deactivated" --fail-at step)
kite_probe_test(exception 1 "unexpected exception: probe asked to throw;probe deactivated"
                --fail-at throw)
kite_probe_test(config_error_before_configure 2 "mpc\\.horizon = -1" --set mpc.horizon=-1
                --fail-at configure)
foreach(sig TERM INT)
  add_test(NAME service_lifecycle.sig${sig}
           COMMAND bash ${_expect} 0 "PASS: SIG${sig}" -- bash ${CMAKE_CURRENT_SOURCE_DIR}/signal_stop.sh
                   $<TARGET_FILE:kite-service-probe> ${sig})
  set_tests_properties(service_lifecycle.sig${sig} PROPERTIES LABELS integration TIMEOUT 60)
endforeach()

# Numeric command-line options (issue 12): out of range or not finite -> exit 2 naming the
# option, before anything starts. kite_option_test(NAME REGEX TARGET ARGS...).
function(kite_option_test name regex target)
  if(NOT TARGET ${target})
    return()
  endif()
  add_test(NAME config_options.${name}
           COMMAND bash ${_expect} 2 ${regex} -- $<TARGET_FILE:${target}> ${ARGN})
  set_tests_properties(config_options.${name} PROPERTIES LABELS integration TIMEOUT 60)
endfunction()
set(_fly_out ${CMAKE_CURRENT_BINARY_DIR}/options_fly)
kite_option_test(kite_fly_duration_negative "--duration: -5 is not a finite number in \\[0, 1e\\+06\\] s"
                 kite-fly --duration -5 --out ${_fly_out})
kite_option_test(kite_fly_duration_nan "--duration: nan is not a finite number" kite-fly --duration nan
                 --out ${_fly_out})
kite_option_test(kite_fly_snapshots "--snapshots: -1 is not a finite number" kite-fly --snapshots 20 -1
                 --out ${_fly_out})
kite_option_test(kite_analyze_plan_v "--v: nan is not a finite number > 0 m/s" kite-analyze plan --v nan)
kite_option_test(kite_analyze_plan_width "--width: -1 is not a finite number >= 0 rad" kite-analyze plan
                 --width -1)
kite_option_test(kite_analyze_plan_lr "--lr: -2 is not a finite number > 0" kite-analyze plan --lr -2)
kite_option_test(kite_analyze_mpc_dtheta "--dtheta: inf is not a finite number" kite-analyze mpc
                 --dtheta inf)
kite_option_test(kite_analyze_mpc_config_fifo "--config = /dev/zero: is a character device" kite-analyze
                 mpc --config /dev/zero)
kite_option_test(kite_analyze_robust_td "t_d = -1: must be \\(0, 10\\] s" kite-analyze robust --td -1)
# The common service options (svc_common/runtime.cpp), through one service each.
kite_option_test(service_domain_id "--domain-id: Value 233 not in range" kite-estimator --domain-id 233)
kite_option_test(service_domain_id_negative "--domain-id" kite-estimator --domain-id -1)
kite_option_test(service_deadline_nan "--deadline-ms: nan is not a finite number in \\[11.5, 20\\] ms"
                 kite-tracking_loop --deadline-ms nan)
kite_option_test(service_rt_priority "--rt-priority: Value 100 not in range" kite-path_planner
                 --rt-priority 100)
kite_option_test(service_cpu "--cpu: Value -2 not in range" kite-mpc_guidance --cpu -2)
kite_option_test(kite_sim_rate_nan "--rate: nan is not a finite number" kite-kite_sim --rate nan)
kite_option_test(kite_sim_udp_port "--udp-port: Value 70000 not in range" kite-kite_sim --udp-port 70000)
kite_option_test(kite_sim_faults_inf "--inject-faults-at: inf is not a finite number" kite-kite_sim
                 --inject-faults-at inf)
kite_option_test(sensor_acquisition_udp_port "--udp-port: Value 80 not in range" kite-sensor_acquisition
                 --udp-port 80)
kite_option_test(monitor_duration "--duration: -5 is not a finite number" kite-monitor --duration -5)
kite_option_test(monitor_settle "--settle: nan is not a finite number" kite-monitor --settle nan)
kite_option_test(recorder_flush "--flush-s: 0 is not a finite number in \\[0.001, 3600\\] s" kite-recorder
                 -o /nonexistent/x.mcap --flush-s 0)
kite_option_test(recorder_chunk_size "--chunk-size: Value 10 not in range" kite-recorder
                 -o /nonexistent/x.mcap --chunk-size 10)
kite_option_test(probe_steps "--steps: Value -1 not in range" kite-service-probe --steps -1)
