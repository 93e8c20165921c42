# Host programs (float, heap, exceptions and Eigen allowed): one program `hpe`
# with one folder per subcommand, shared code in tools/common and in named
# library folders under tools/lib. Every folder has its own CMakeLists.txt and
# uses only the four helpers below. A subcommand folder never includes another
# subcommand folder's headers (the ctest tools_rules.includes checks it).
execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} describe --always --dirty
                OUTPUT_VARIABLE HPE_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT HPE_GIT_DESCRIBE)
  set(HPE_GIT_DESCRIBE "unknown")
endif()

# hpe_tool_library(NAME SOURCES ... [LIBS ...]): a static library of shared host code.
function(hpe_tool_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_link_libraries(${name} PUBLIC ${ARG_LIBS})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  hpe_host_target(${name})
endfunction()

# hpe_subcommand(NAME SOURCES ... [LIBS ...]): the subcommand `hpe NAME` as the library
# hpe_cmd_NAME, linked into `hpe` (and into tests that run it). Its entry point is declared in
# tools/hpe/commands.h and listed in tools/hpe/main.cpp.
function(hpe_subcommand name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  hpe_tool_library(hpe_cmd_${name} SOURCES ${ARG_SOURCES} LIBS hpe_tools_common ${ARG_LIBS})
  target_compile_definitions(hpe_cmd_${name} PRIVATE HPE_HOST_TOOLS_ON=${HPE_HOST_TOOLS_ON})
  target_link_libraries(hpe PRIVATE hpe_cmd_${name})
endfunction()

# hpe_tool_program(NAME SOURCES ... [LIBS ...] [SYSTEM_INCLUDES ...]): a host program in bin/
# beside hpe (helpers that link OpenCV or Google Benchmark, which hpe itself never links).
function(hpe_tool_program name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;SYSTEM_INCLUDES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  if(ARG_SYSTEM_INCLUDES)
    target_include_directories(${name} SYSTEM PRIVATE ${ARG_SYSTEM_INCLUDES})
  endif()
  target_compile_definitions(${name} PRIVATE HPE_SOURCE_DIR_FOR_BENCH="${PROJECT_SOURCE_DIR}"
    HPE_DEFAULT_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  hpe_host_target(${name})
endfunction()

# hpe_bench_program(NAME ...): bin/hpe-bench-NAME (as hpe_tool_program), run as `hpe bench NAME`
# (one line in kBenches, tools/bench/bench.cpp).
function(hpe_bench_program name)
  hpe_tool_program(hpe-bench-${name} ${ARGN})
endfunction()

# hpe_host_package(TARGET VAR PACKAGE IMPORTED DEBIAN_PACKAGE WITHOUT): a Debian library of the host
# side. Found: TARGET links IMPORTED and VAR is 1. Missing: an error where the host tools are built,
# otherwise (a board build) VAR is 0 and the message says what the build does WITHOUT it. VAR is
# also a cache entry (for tests and the command table) and a definition of TARGET.
function(hpe_host_package target var package imported debian without)
  find_package(${package} QUIET)
  if(${package}_FOUND)
    target_link_libraries(${target} PRIVATE ${imported})
    set(found 1)
  elseif(HPE_HOST_TOOLS)
    message(FATAL_ERROR "${package} not found: install Debian's ${debian} (toolchains/setup-debian.sh)")
  else()
    message(STATUS "${package} not found: ${without}")
    set(found 0)
  endif()
  set(${var} ${found} CACHE INTERNAL "${package} found")
  target_compile_definitions(${target} PRIVATE ${var}=${found})
endfunction()

set(HPE_HOST_TOOLS_ON 0)
if(HPE_HOST_TOOLS)
  set(HPE_HOST_TOOLS_ON 1)
endif()

add_executable(hpe hpe/main.cpp)
hpe_host_target(hpe)

# The default pose model (made by hpe train, tools/train/README.md): hpe run links it in as bytes,
# hpe info says whether it did.
set(HPE_DEFAULT_MODEL ${PROJECT_SOURCE_DIR}/tools/train/models/default_pose.blob)
set(HPE_HAVE_DEFAULT_MODEL 0)
set(HPE_DEFAULT_MODEL_BYTES 0)
if(EXISTS ${HPE_DEFAULT_MODEL})
  set(HPE_HAVE_DEFAULT_MODEL 1)
  file(SIZE ${HPE_DEFAULT_MODEL} HPE_DEFAULT_MODEL_BYTES)
  # A new model re-runs the configuration, so that hpe info's size follows it.
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${HPE_DEFAULT_MODEL})
endif()

# Shared code first (libraries), then the subcommands.
add_subdirectory(common)
add_subdirectory(lib/calib)
add_subdirectory(lib/cascade)
add_subdirectory(lib/stereo)
add_subdirectory(lib/engine)
add_subdirectory(lib/sensor)
add_subdirectory(lib/board)
add_subdirectory(lib/slots)
add_subdirectory(info)
add_subdirectory(blob)
add_subdirectory(run)
add_subdirectory(calib)
add_subdirectory(stereo)
if(HPE_HAVE_PUGIXML)
  add_subdirectory(cascade)  # reads XML: not in a board build without pugixml
endif()
add_subdirectory(detect)
add_subdirectory(install)
if(HPE_HOST_TOOLS)
  add_subdirectory(synth)
  add_subdirectory(train)
  add_subdirectory(eval)
  add_subdirectory(bench)
endif()
# The command table lists what this build has.
target_compile_definitions(hpe PRIVATE HPE_HOST_TOOLS_ON=${HPE_HOST_TOOLS_ON} HPE_CASCADE_ON=${HPE_HAVE_PUGIXML})
