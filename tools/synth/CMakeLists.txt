# hpe synth (host only): software renderer, parametric people, room, sensor
# model and the dataset writer.
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
hpe_subcommand(synth
  SOURCES mesh.cpp person.cpp render.cpp world.cpp dataset.cpp scan.cpp synth_command.cpp
  LIBS hpe_tools_sensor Threads::Threads Eigen3::Eigen)
# JPEG textures for --texture (Debian libjpeg62-turbo-dev); PPM works without.
find_package(JPEG QUIET)
if(JPEG_FOUND)
  target_link_libraries(hpe_cmd_synth PRIVATE JPEG::JPEG)
  target_compile_definitions(hpe_cmd_synth PRIVATE HPE_SYNTH_JPEG=1)
else()
  target_compile_definitions(hpe_cmd_synth PRIVATE HPE_SYNTH_JPEG=0)
endif()

# Haar check (needs OpenCV): detection rate of OpenCV's frontal-face cascade on
# near-frontal frames of a dataset.
find_package(OpenCV QUIET COMPONENTS core imgproc objdetect imgcodecs)
if(OpenCV_FOUND AND HPE_BUILD_BENCHMARKS)
  hpe_tool_program(synth_haar_check SOURCES haar_check.cpp LIBS hpe_tools_common ${OpenCV_LIBS}
                   SYSTEM_INCLUDES ${OpenCV_INCLUDE_DIRS})
endif()

# The built-in demo sequence (`hpe synth --preset demo`), made at build time
# from the project's own parametric assets: build/<preset>/demo.
add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/demo/frames.csv
  COMMAND hpe synth --preset demo -o ${CMAKE_BINARY_DIR}/demo --quiet --force
  DEPENDS hpe
  COMMENT "hpe synth --preset demo -> ${CMAKE_BINARY_DIR}/demo")
add_custom_target(synth_demo ALL DEPENDS ${CMAKE_BINARY_DIR}/demo/frames.csv)
