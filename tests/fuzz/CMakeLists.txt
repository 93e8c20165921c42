# Fuzz targets. With HPE_FUZZ (the `fuzz` preset, clang) each is a libFuzzer
# binary: build/fuzz/tests/fuzz_blob -runs=1000000. Otherwise each links the
# mutation driver and runs as a ctest test in every build (qemu included).
function(hpe_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;SMOKE_RUNS" ${ARGN})
  if(HPE_FUZZ)
    add_executable(${name} ${ARG_SOURCES})
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${name} ${ARG_SOURCES} fuzz_driver.cpp)
    set(runs ${ARG_SMOKE_RUNS})
    if(CMAKE_CROSSCOMPILING)
      math(EXPR runs "${runs} / 10")
    endif()
    add_test(NAME fuzz.${name} COMMAND ${name} --runs ${runs})
    set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz)
  endif()
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  hpe_host_target(${name})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
endfunction()

hpe_fuzz_target(fuzz_blob SOURCES fuzz_blob.cpp fuzz_blob_seeds.cpp LIBS hpe_core hpe_tools_common SMOKE_RUNS 200000)
hpe_fuzz_target(fuzz_svs_ini SOURCES fuzz_svs_ini.cpp LIBS hpe_tools_calib SMOKE_RUNS 30000)
hpe_fuzz_target(fuzz_calibration_blob SOURCES fuzz_calibration_blob.cpp
  LIBS hpe_stereo_rectify hpe_tools_calib SMOKE_RUNS 300000)
hpe_fuzz_target(fuzz_image_io SOURCES fuzz_image_io.cpp LIBS hpe_tools_common SMOKE_RUNS 100000)
hpe_fuzz_target(fuzz_cascade_blob SOURCES fuzz_cascade_blob.cpp LIBS hpe_face hpe_tools_cascade SMOKE_RUNS 100000)
# The XML path (pugixml); a board build without it reads no XML. (run-tests.sh finds the fuzz
# targets by lines starting with hpe_fuzz_target: keep them unindented.)
if(HPE_HAVE_PUGIXML)
hpe_fuzz_target(fuzz_cascade_xml SOURCES fuzz_cascade_xml.cpp LIBS hpe_tools_cascade SMOKE_RUNS 30000)
endif()
hpe_fuzz_target(fuzz_dataset SOURCES fuzz_dataset.cpp LIBS hpe_tools_common SMOKE_RUNS 30000)
