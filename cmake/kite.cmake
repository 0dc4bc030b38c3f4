# Helpers shared by every folder.

# kite_library(NAME kite_x SOURCES a.cpp ... DEPS ...): a core library of common/.
# Public headers are included as "x/header.hpp" from common/.
function(kite_library)
  cmake_parse_arguments(A "" "NAME" "SOURCES;DEPS" ${ARGN})
  add_library(${A_NAME} STATIC ${A_SOURCES})
  target_include_directories(${A_NAME} PUBLIC ${CMAKE_SOURCE_DIR}/common)
  target_link_libraries(${A_NAME} PUBLIC ${A_DEPS} PRIVATE kite_warnings)
endfunction()

# kite_test(NAME t SOURCES ... DEPS ... LABELS unit|integration [TIMEOUT s]):
# a GoogleTest binary registered with CTest, one CTest entry per test case.
function(kite_test)
  if(NOT KITE_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(A "" "NAME;TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  if(NOT A_LABELS)
    set(A_LABELS unit)
  endif()
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 300)
  endif()
  add_executable(${A_NAME} ${A_SOURCES})
  set_target_properties(${A_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_link_libraries(${A_NAME} PRIVATE ${A_DEPS} GTest::gtest GTest::gtest_main kite_warnings)
  target_compile_definitions(${A_NAME} PRIVATE KITE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                             KITE_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${A_NAME} PROPERTIES LABELS "${A_LABELS}" TIMEOUT ${A_TIMEOUT}
                       DISCOVERY_TIMEOUT 60)
endfunction()
