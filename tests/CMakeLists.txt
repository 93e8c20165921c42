# GoogleTest through CTest. Built from Debian's googletest sources so that the
# cross builds and the sanitizer build get a matching libgtest.
set(HPE_GTEST_SRC /usr/src/googletest CACHE PATH "GoogleTest sources (Debian package googletest)")
if(NOT EXISTS ${HPE_GTEST_SRC}/CMakeLists.txt)
  message(FATAL_ERROR "GoogleTest sources not found at ${HPE_GTEST_SRC}: run toolchains/setup-debian.sh")
endif()
set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
set(BUILD_GMOCK ON CACHE BOOL "" FORCE)
add_subdirectory(${HPE_GTEST_SRC} ${CMAKE_BINARY_DIR}/googletest EXCLUDE_FROM_ALL SYSTEM)

include(GoogleTest)

add_library(hpe_test_support STATIC
  support/golden.cpp
  support/shared_data.cpp)
target_link_libraries(hpe_test_support PUBLIC hpe_core GTest::gtest hpe_tools_common)
target_include_directories(hpe_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(hpe_test_support PUBLIC
  HPE_GOLDEN_DIR="${PROJECT_SOURCE_DIR}/tests/data/golden"
  HPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HPE_TEST_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")
hpe_host_target(hpe_test_support)
# The heap guard replaces the global allocation functions: an object library,
# so every test executable links it whether or not it names it.
add_library(hpe_heap_guard OBJECT support/heap_guard.cpp)
target_include_directories(hpe_heap_guard PUBLIC ${PROJECT_SOURCE_DIR})

# hpe_test(NAME SOURCES ... LIBS ...): one gtest executable, each case a ctest test.
# hpe_expect_failure(NAME EXIT MATCH COMMAND...): a command-line test that
# passes only when the command exits with EXIT and says MATCH
# (tests/support/expect_failure.cmake). COMMAND's first word may be a target.
function(hpe_expect_failure name exit match)
  set(cmd "")
  foreach(a IN LISTS ARGN)
    if(TARGET ${a})
      list(APPEND cmd $<TARGET_FILE:${a}>)
    else()
      list(APPEND cmd ${a})
    endif()
  endforeach()
  string(REPLACE ";" "\\;" cmd_escaped "${cmd}")
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -DEXIT=${exit} "-DMATCH=${match}" "-DCMD=${cmd}"
           "-DEMU=${CMAKE_CROSSCOMPILING_EMULATOR}" -P ${PROJECT_SOURCE_DIR}/tests/support/expect_failure.cmake)
  set_tests_properties(${name} PROPERTIES LABELS cli)
endfunction()

# The cross build's target name for the scripts run under qemu (package, board bench).
if(HPE_TRIPLE STREQUAL "aarch64-linux-gnu")
  set(HPE_CROSS_TARGET aarch64)
else()
  set(HPE_CROSS_TARGET armhf)
endif()

function(hpe_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES} $<TARGET_OBJECTS:hpe_heap_guard>)
  target_link_libraries(${name} PRIVATE hpe_test_support GTest::gtest_main ${ARG_LIBS})
  hpe_host_target(${name})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120
                       WORKING_DIRECTORY ${CMAKE_BINARY_DIR} PROPERTIES LABELS unit)
endfunction()

add_subdirectory(core)
add_subdirectory(face)
add_subdirectory(fuzz)
add_subdirectory(rules)
add_subdirectory(stereo)
add_subdirectory(camera)
add_subdirectory(tools)
add_subdirectory(filter)
add_subdirectory(pose)
add_subdirectory(train)
add_subdirectory(eval)
add_subdirectory(pipeline)
add_subdirectory(bench)
if(HPE_HOST_TOOLS)
  add_subdirectory(synth)
endif()
add_subdirectory(hal)
add_subdirectory(package)
