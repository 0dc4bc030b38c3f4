# kite-recorder (docs/replay.md) and kite_recording, the MCAP side shared with kite-replay:
# the IDL texts of idl/*.idl bundled and embedded at build time, RecordingFile, SampleQueue.
if(TARGET kite_mcap AND TARGET kite_msgs)
  add_executable(kite_idl_embed idl_embed.cpp)
  target_link_libraries(kite_idl_embed PRIVATE kite_mcap kite_warnings)
  set_target_properties(kite_idl_embed PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

  set(_idl_files header.idl measurement.idl kite_state.idl model_parameters.idl
      reference_path.idl tracking_limits.idl heading_command.idl steering_command.idl
      hold_plan.idl       sim_truth.idl health.idl ownership.idl)
  set(_idl_abs)
  foreach(_f ${_idl_files})
    list(APPEND _idl_abs ${KITE_IDL_DIR}/${_f})
  endforeach()
  set(_embedded ${CMAKE_CURRENT_BINARY_DIR}/embedded_idl.cpp)
  add_custom_command(OUTPUT ${_embedded}
    COMMAND kite_idl_embed ${_embedded} ${KITE_IDL_DIR} ${_idl_files}
    DEPENDS kite_idl_embed ${_idl_abs}
    COMMENT "kite_idl_embed: bundling idl/*.idl into the recorder's schemas"
    VERBATIM)

  kite_library(NAME kite_recording SOURCES recording_file.cpp ${_embedded}
               DEPS kite_mcap kite_replay_io kite_dds)
  target_include_directories(kite_recording PUBLIC ${CMAKE_SOURCE_DIR}/services)

  add_executable(kite-recorder main.cpp)
  target_link_libraries(kite-recorder PRIVATE kite_recording kite_replay_io kite_service kite_svc
                        kite_dds spdlog::spdlog CLI11::CLI11 kite_warnings)
endif()
