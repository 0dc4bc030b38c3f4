# kite-analyze: one executable, one subcommand per *_command.cpp in this folder (globbed, so a
# new subcommand file needs no edit here; see commands.hpp). A subcommand that needs more
# libraries adds them in an optional <name>_command.cmake next to it (included below).
file(GLOB _kite_analyze_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(kite-analyze ${_kite_analyze_sources})
target_include_directories(kite-analyze PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(kite-analyze PRIVATE kite_robust kite_planner kite_model CLI11::CLI11
                      nlohmann_json::nlohmann_json kite_warnings)
foreach(_lib kite_mpc kite_qp)
  if(TARGET ${_lib})
    target_link_libraries(kite-analyze PRIVATE ${_lib})
  endif()
endforeach()
file(GLOB _kite_analyze_cmake ${CMAKE_CURRENT_SOURCE_DIR}/*_command.cmake)
foreach(_f ${_kite_analyze_cmake})
  include(${_f})
endforeach()

kite_test(NAME kite_analyze_test SOURCES test/kite_analyze_test.cpp
          DEPS nlohmann_json::nlohmann_json LABELS integration TIMEOUT 120)
if(TARGET kite_analyze_test)
  add_dependencies(kite_analyze_test kite-analyze)
endif()
