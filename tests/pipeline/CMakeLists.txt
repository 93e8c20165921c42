# The engine pipeline on the demo sequence. The host preset renders the demo
# (tools/synth) and writes the reference output hashes beside it; every other
# build (host-asan, aarch64, armhf) reads that demo and compares
# (run-tests.sh builds host first). HPE_DEMO_DIR overrides the demo's place.
hpe_test(pipeline_test SOURCES pipeline_demo_test.cpp
  LIBS hpe_pipeline hpe_tools_engine hpe_tools_common)
set(_reference_dir ${PROJECT_SOURCE_DIR}/build/host)
cmake_path(COMPARE "${CMAKE_BINARY_DIR}" EQUAL "${_reference_dir}" _is_reference)
if(_is_reference)
  add_dependencies(pipeline_test synth_demo)
  set(_writes 1)
else()
  set(_writes 0)
endif()
get_filename_component(_build_name ${CMAKE_BINARY_DIR} NAME)
target_compile_definitions(pipeline_test PRIVATE HPE_DEFAULT_DEMO_DIR="${_reference_dir}/demo"
  HPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HPE_WRITES_REFERENCE=${_writes} HPE_BUILD_NAME="${_build_name}/${CMAKE_SYSTEM_PROCESSOR}")
