# Tests of the engine-rules check itself: it must pass on engine/ and refuse
# libraries that use floating point, the heap or the OS, and sources that
# mention them.
get_property(_engine_libs GLOBAL PROPERTY HPE_ENGINE_LIBS)
set(_check_env HPE_NM=${CMAKE_NM} HPE_OBJDUMP=${CMAKE_OBJDUMP} HPE_SANITIZE=$<BOOL:${HPE_SANITIZE}>)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64)$")
  list(APPEND _check_env HPE_ARCH=aarch64)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^arm")
  list(APPEND _check_env HPE_ARCH=armhf)
else()
  list(APPEND _check_env HPE_ARCH=x86_64)
endif()
set(_script ${PROJECT_SOURCE_DIR}/toolchains/check-engine-binaries.sh)

set(_libs "")
foreach(l IN LISTS _engine_libs)
  list(APPEND _libs $<TARGET_FILE:${l}>)
endforeach()
add_test(NAME engine_rules.engine_is_clean
         COMMAND ${CMAKE_COMMAND} -E env ${_check_env} bash ${_script} ${PROJECT_SOURCE_DIR}/engine ${_libs})
set_tests_properties(engine_rules.engine_is_clean PROPERTIES PASS_REGULAR_EXPRESSION "engine rules: ok")

foreach(v float heap os)
  add_library(rules_${v} STATIC ${v}_violation.cpp)
  target_compile_options(rules_${v} PRIVATE -O2 -fno-exceptions -fno-rtti)
endforeach()
set(_empty ${CMAKE_CURRENT_SOURCE_DIR}/empty)
add_test(NAME engine_rules.refuses_float_instructions
         COMMAND ${CMAKE_COMMAND} -E env ${_check_env} bash ${_script} ${_empty} $<TARGET_FILE:rules_float>)
set_tests_properties(engine_rules.refuses_float_instructions PROPERTIES
  PASS_REGULAR_EXPRESSION "floating-point instruction in librules_float")
add_test(NAME engine_rules.refuses_heap
         COMMAND ${CMAKE_COMMAND} -E env ${_check_env} bash ${_script} ${_empty} $<TARGET_FILE:rules_heap>)
set_tests_properties(engine_rules.refuses_heap PROPERTIES
  PASS_REGULAR_EXPRESSION "forbidden external symbol 'operator new\\(unsigned (long|int)\\)'.*forbidden external symbol 'malloc'|forbidden external symbol 'malloc'.*forbidden external symbol 'operator new")
add_test(NAME engine_rules.refuses_os_calls
         COMMAND ${CMAKE_COMMAND} -E env ${_check_env} bash ${_script} ${_empty} $<TARGET_FILE:rules_os>)
set_tests_properties(engine_rules.refuses_os_calls PROPERTIES
  PASS_REGULAR_EXPRESSION "forbidden external symbol 'puts'")
add_test(NAME engine_rules.refuses_float_and_new_in_sources
         COMMAND ${CMAKE_COMMAND} -E env ${_check_env} bash ${_script} ${CMAKE_CURRENT_SOURCE_DIR}/lint_violations
                 $<TARGET_FILE:hpe_core>)
set_tests_properties(engine_rules.refuses_float_and_new_in_sources PROPERTIES
  PASS_REGULAR_EXPRESSION "bad.cpp:3: forbidden header.*bad.cpp:4: floating-point type.*bad.cpp:5: floating-point literal.*bad.cpp:6: heap allocation")
# Exceptions and RTTI in a binary (built with them on): the symbol check refuses them.
add_library(rules_throw STATIC throw_violation.cpp)
target_compile_options(rules_throw PRIVATE -O2 -fexceptions -fno-rtti)
add_library(rules_rtti STATIC rtti_violation.cpp)
target_compile_options(rules_rtti PRIVATE -O2 -fno-exceptions -frtti)
add_test(NAME engine_rules.refuses_exceptions
         COMMAND ${CMAKE_COMMAND} -E env ${_check_env} bash ${_script} ${_empty} $<TARGET_FILE:rules_throw>)
set_tests_properties(engine_rules.refuses_exceptions PROPERTIES
  PASS_REGULAR_EXPRESSION "forbidden external symbol '__cxa_(allocate_exception|throw)'")
add_test(NAME engine_rules.refuses_rtti
         COMMAND ${CMAKE_COMMAND} -E env ${_check_env} bash ${_script} ${_empty} $<TARGET_FILE:rules_rtti>)
set_tests_properties(engine_rules.refuses_rtti PROPERTIES
  PASS_REGULAR_EXPRESSION "forbidden external symbol '(__dynamic_cast|vtable for __cxxabiv1::__si_class_type_info)'")
# The rest of the source lint: exceptions, RTTI, includes of hal/ and tools/, inline assembly,
# floating-point builtins and __float128.
add_test(NAME engine_rules.refuses_throw_rtti_asm_builtins_and_includes_in_sources
         COMMAND ${CMAKE_COMMAND} -E env ${_check_env} bash ${_script} ${CMAKE_CURRENT_SOURCE_DIR}/lint_violations_more
                 $<TARGET_FILE:hpe_core>)
set_tests_properties(engine_rules.refuses_throw_rtti_asm_builtins_and_includes_in_sources PROPERTIES
  PASS_REGULAR_EXPRESSION "bad.cpp:2: engine/ must not include hal/ or tools/.*bad.cpp:3: engine/ must not include hal/ or tools/.*bad.cpp:4: exception.*bad.cpp:5: exception.*bad.cpp:8: RTTI.*bad.cpp:9: RTTI.*bad.cpp:10: inline assembly.*bad.cpp:11: floating-point builtin.*bad.cpp:12: floating-point type")

# Every engine header in one translation unit, templates instantiated and inline functions
# emitted, through the binary checks (symbols and instructions) with the engine libraries.
file(GLOB_RECURSE _engine_headers CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/engine/*.h)
list(SORT _engine_headers)
set(_all "// Made by tests/rules/CMakeLists.txt: every engine header.\n#pragma once\n")
foreach(h IN LISTS _engine_headers)
  string(APPEND _all "#include \"${h}\"\n")
endforeach()
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/engine_all_headers.h CONTENT "${_all}")
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-fkeep-inline-functions HPE_HAVE_KEEP_INLINE)
add_library(rules_engine_headers STATIC engine_instantiations.cpp)
target_include_directories(rules_engine_headers PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_compile_options(rules_engine_headers PRIVATE ${HPE_ENGINE_FLAGS})
target_compile_definitions(rules_engine_headers PRIVATE HPE_MAX_WIDTH=${HPE_MAX_WIDTH} HPE_MAX_HEIGHT=${HPE_MAX_HEIGHT})
if(HPE_HAVE_KEEP_INLINE)
  target_compile_options(rules_engine_headers PRIVATE -fkeep-inline-functions)
endif()
add_test(NAME engine_rules.every_header_instantiated_is_clean
         COMMAND ${CMAKE_COMMAND} -E env ${_check_env} "HPE_RULES_SCOPE=3hpe" "HPE_RULES_SCOPE_LIBS=rules_engine_headers"
                 bash ${_script} ${_empty} $<TARGET_FILE:rules_engine_headers> ${_libs})
set_tests_properties(engine_rules.every_header_instantiated_is_clean PROPERTIES PASS_REGULAR_EXPRESSION "engine rules: ok")

set_tests_properties(engine_rules.engine_is_clean engine_rules.refuses_float_instructions engine_rules.refuses_heap
  engine_rules.refuses_os_calls engine_rules.refuses_float_and_new_in_sources engine_rules.refuses_exceptions
  engine_rules.refuses_rtti engine_rules.refuses_throw_rtti_asm_builtins_and_includes_in_sources
  engine_rules.every_header_instantiated_is_clean PROPERTIES LABELS rules)

# The include rule of tools/: no subcommand folder includes another's (shared code lives in
# tools/common and tools/lib/<name>); tests include tools/common, tools/lib and their own
# subcommand only. And the check itself refuses the violations in tool_include_violations/.
set(_tool_check ${PROJECT_SOURCE_DIR}/toolchains/check-tool-includes.sh)
set(_tool_bad ${CMAKE_CURRENT_SOURCE_DIR}/tool_include_violations)
add_test(NAME tools_rules.includes COMMAND bash ${_tool_check} ${PROJECT_SOURCE_DIR}/tools)
set_tests_properties(tools_rules.includes PROPERTIES PASS_REGULAR_EXPRESSION "tool includes: ok")
add_test(NAME tools_rules.test_includes COMMAND bash ${_tool_check} --tests ${PROJECT_SOURCE_DIR}/tests)
set_tests_properties(tools_rules.test_includes PROPERTIES PASS_REGULAR_EXPRESSION "tool includes: ok")
add_test(NAME tools_rules.refuses_cross_includes COMMAND bash ${_tool_check} ${_tool_bad}/tools)
set_tests_properties(tools_rules.refuses_cross_includes PROPERTIES PASS_REGULAR_EXPRESSION
  "tools/common/bad.h:1: includes \"tools/lib/x/x.h\".*tools/lib/x/bad.cpp:1: includes \"tools/run/y.h\".*tools/run/bad.cpp:1: includes \"tools/calib/remap.h\"")
add_test(NAME tools_rules.refuses_cross_includes_in_tests COMMAND bash ${_tool_check} --tests ${_tool_bad}/tests)
set_tests_properties(tools_rules.refuses_cross_includes_in_tests PROPERTIES PASS_REGULAR_EXPRESSION
  "tests/face/bad_test.cpp:2: includes \"tools/detect/x.h\"")
# What the rule allows: own folder, tools/common, tools/lib, tools/hpe/commands.h.
add_test(NAME tools_rules.allows_common_lib_and_commands COMMAND bash ${_tool_check} ${_tool_bad}/allowed/tools)
set_tests_properties(tools_rules.allows_common_lib_and_commands PROPERTIES PASS_REGULAR_EXPRESSION "tool includes: ok")
set_tests_properties(tools_rules.includes tools_rules.test_includes tools_rules.refuses_cross_includes
  tools_rules.refuses_cross_includes_in_tests tools_rules.allows_common_lib_and_commands PROPERTIES LABELS rules)
