# The engine pipeline on the demo sequence. The host preset renders the demo
# (tools/synth); every other build (host-asan, aarch64, armhf) reads that demo
# (run-tests.sh builds host first), and every build compares the engine's
# outputs with the committed golden. HPE_DEMO_DIR overrides the demo's place.
hpe_test(pipeline_test SOURCES pipeline_demo_test.cpp
  LIBS hpe_pipeline hpe_tools_engine hpe_tools_common)
set(_reference_dir ${PROJECT_SOURCE_DIR}/build/host)
cmake_path(COMPARE "${CMAKE_BINARY_DIR}" EQUAL "${_reference_dir}" _is_reference)
if(_is_reference)
  add_dependencies(pipeline_test synth_demo)
endif()
get_filename_component(_build_name ${CMAKE_BINARY_DIR} NAME)
target_compile_definitions(pipeline_test PRIVATE HPE_DEFAULT_DEMO_DIR="${_reference_dir}/demo"
  HPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HPE_BUILD_NAME="${_build_name}/${CMAKE_SYSTEM_PROCESSOR}")
# The soak (PipelineSoak): 10^4 frames in the host release build, four loops of the demo under
# the sanitizers and qemu (the CI's time); HPE_SOAK_FRAMES overrides (README: 10^6).
if(CMAKE_CROSSCOMPILING OR HPE_SANITIZE)
  target_compile_definitions(pipeline_test PRIVATE HPE_SOAK_DEFAULT_FRAMES=304)
else()
  target_compile_definitions(pipeline_test PRIVATE HPE_SOAK_DEFAULT_FRAMES=10000)
endif()
