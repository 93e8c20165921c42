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
hpe_fuzz_target(fuzz_pose_model SOURCES fuzz_pose_model.cpp LIBS hpe_pose hpe_tools_pose SMOKE_RUNS 30000)
hpe_fuzz_target(fuzz_deinterlace SOURCES fuzz_deinterlace.cpp LIBS hpe_camera_decode SMOKE_RUNS 300000)
hpe_fuzz_target(fuzz_uvc_payload SOURCES fuzz_uvc_payload.cpp LIBS hpe_hal_uvc_payload SMOKE_RUNS 300000)
# The host readers of files users hand to hpe synth, hpe stereo and the stereo quality tests: the
# glTF head scan and its texture (sources in tests/synth, built here with tools/synth's, so that the fuzz preset,
# which has no host subcommands, fuzzes them too), 16-bit PGM, a Middlebury set's info.txt, and the
# command-line parser.
find_package(Eigen3 3.3 QUIET NO_MODULE)
find_package(JPEG QUIET)
if(TARGET Eigen3::Eigen)
hpe_fuzz_target(fuzz_glb SOURCES ${PROJECT_SOURCE_DIR}/tests/synth/fuzz_glb.cpp ${PROJECT_SOURCE_DIR}/tools/synth/scan.cpp
  ${PROJECT_SOURCE_DIR}/tools/synth/mesh.cpp LIBS hpe_tools_common Eigen3::Eigen SMOKE_RUNS 30000)
hpe_fuzz_target(fuzz_texture SOURCES ${PROJECT_SOURCE_DIR}/tests/synth/fuzz_texture.cpp ${PROJECT_SOURCE_DIR}/tools/synth/scan.cpp
  ${PROJECT_SOURCE_DIR}/tools/synth/mesh.cpp LIBS hpe_tools_common Eigen3::Eigen SMOKE_RUNS 20000)
  foreach(t fuzz_glb fuzz_texture)
    if(JPEG_FOUND)
      target_link_libraries(${t} PRIVATE JPEG::JPEG)
      target_compile_definitions(${t} PRIVATE HPE_SYNTH_JPEG=1)
    else()
      target_compile_definitions(${t} PRIVATE HPE_SYNTH_JPEG=0)
    endif()
  endforeach()
endif()
hpe_fuzz_target(fuzz_pgm16 SOURCES fuzz_pgm16.cpp LIBS hpe_tools_common SMOKE_RUNS 100000)
hpe_fuzz_target(fuzz_middlebury_info SOURCES fuzz_middlebury_info.cpp LIBS hpe_stereo_tools SMOKE_RUNS 100000)
hpe_fuzz_target(fuzz_cli SOURCES fuzz_cli.cpp LIBS hpe_tools_common SMOKE_RUNS 20000)
