# Version shown by --version: the project version, plus git describe when cheap (taken at
# configure time; re-run cmake to refresh it).
set(_kite_git "")
find_package(Git QUIET)
if(GIT_FOUND AND EXISTS ${CMAKE_SOURCE_DIR}/.git)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty --tags
                  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE _kite_git
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET TIMEOUT 5)
endif()

kite_library(NAME kite_service SOURCES service.cpp
             DEPS kite_system_config spdlog::spdlog CLI11::CLI11 Threads::Threads)
set_source_files_properties(service.cpp PROPERTIES COMPILE_DEFINITIONS
  "KITE_VERSION=\"${PROJECT_VERSION}\";KITE_GIT_DESCRIBE=\"${_kite_git}\";KITE_SOURCE_DIR=\"${CMAKE_SOURCE_DIR}\"")
kite_test(NAME service_test SOURCES test/rate_limited_log_test.cpp DEPS kite_service LABELS unit)
