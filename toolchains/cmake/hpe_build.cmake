# Build rules shared by every target: warnings, sanitizers, the firmware flags
# of engine/ and the check that keeps engine/ binaries free of float, heap,
# exceptions and OS calls.

include_guard(GLOBAL)

if(HPE_SANITIZE)
  set(_hpe_san -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_compile_options(${_hpe_san})
  add_link_options(${_hpe_san})
endif()

# Board capacity profile -> compile-time image capacity of every engine buffer.
if(HPE_BOARD_PROFILE STREQUAL "vga")
  set(HPE_MAX_WIDTH 640)
  set(HPE_MAX_HEIGHT 480)
elseif(HPE_BOARD_PROFILE STREQUAL "qvga")
  set(HPE_MAX_WIDTH 320)
  set(HPE_MAX_HEIGHT 240)
else()
  message(FATAL_ERROR "HPE_BOARD_PROFILE must be vga or qvga, not '${HPE_BOARD_PROFILE}'")
endif()

set(HPE_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wcast-align -Wmissing-declarations)
# Firmware flags (TFLite Micro's set): no exceptions, no RTTI, no guard calls
# for function-local statics.
set(HPE_ENGINE_FLAGS -fno-exceptions -fno-rtti -fno-threadsafe-statics -Werror ${HPE_WARNINGS})

# hpe_engine_library(NAME SOURCES ... [DEPS ...]): one static library per stage.
function(hpe_engine_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${HPE_ENGINE_FLAGS})
  target_compile_definitions(${name} PUBLIC HPE_MAX_WIDTH=${HPE_MAX_WIDTH} HPE_MAX_HEIGHT=${HPE_MAX_HEIGHT})
  if(ARG_DEPS)
    target_link_libraries(${name} PUBLIC ${ARG_DEPS})
  endif()
  set_property(GLOBAL APPEND PROPERTY HPE_ENGINE_LIBS ${name})
endfunction()

# Host code (hal/, tools/, tests/): warnings on, not errors.
function(hpe_host_target name)
  target_compile_options(${name} PRIVATE ${HPE_WARNINGS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
endfunction()

# After every engine library is defined: a target in ALL that runs
# toolchains/check-engine-binaries.sh on them and on engine/ sources, so a
# float, a new/malloc, an exception or an OS call in engine/ fails the build.
function(hpe_add_engine_rules_check)
  get_property(libs GLOBAL PROPERTY HPE_ENGINE_LIBS)
  set(files "")
  foreach(l IN LISTS libs)
    list(APPEND files $<TARGET_FILE:${l}>)
  endforeach()
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$")
    set(arch x86_64)
  elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64)$")
    set(arch aarch64)
  elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^arm")
    set(arch armhf)
  else()
    set(arch ${CMAKE_SYSTEM_PROCESSOR})
  endif()
  set(sanitize 0)
  if(HPE_SANITIZE)
    set(sanitize 1)
  endif()
  set(stamp ${CMAKE_BINARY_DIR}/engine_rules.ok)
  set(cmd ${CMAKE_COMMAND} -E env HPE_NM=${CMAKE_NM} HPE_OBJDUMP=${CMAKE_OBJDUMP} HPE_ARCH=${arch}
          HPE_SANITIZE=${sanitize}
          bash ${PROJECT_SOURCE_DIR}/toolchains/check-engine-binaries.sh ${PROJECT_SOURCE_DIR}/engine ${files})
  file(GLOB_RECURSE engine_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/engine/*.h ${PROJECT_SOURCE_DIR}/engine/*.cpp)
  add_custom_command(OUTPUT ${stamp}
    COMMAND ${cmd}
    COMMAND ${CMAKE_COMMAND} -E touch ${stamp}
    DEPENDS ${libs} ${engine_sources} ${PROJECT_SOURCE_DIR}/toolchains/check-engine-binaries.sh
    COMMENT "Checking engine/ for float, heap, exceptions and OS calls"
    VERBATIM)
  add_custom_target(engine_rules ALL DEPENDS ${stamp})
  set(HPE_ENGINE_RULES_CMD ${cmd} PARENT_SCOPE)
endfunction()

if(HPE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HPE_FUZZ needs clang (use the fuzz preset)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# hpe_embedded_blob(TARGET FILE SYMBOL): links FILE's bytes into TARGET as
# `const uint8_t SYMBOL[]` and `const size_t SYMBOL_size` (regenerated when
# FILE changes).
function(hpe_embedded_blob target file symbol)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/${symbol}.cpp)
  add_custom_command(OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -DIN=${file} -DOUT=${out} -DSYMBOL=${symbol}
            -P ${PROJECT_SOURCE_DIR}/toolchains/cmake/embed_blob.cmake
    DEPENDS ${file} ${PROJECT_SOURCE_DIR}/toolchains/cmake/embed_blob.cmake
    COMMENT "Embedding ${file}" VERBATIM)
  target_sources(${target} PRIVATE ${out})
endfunction()
