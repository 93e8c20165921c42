# hpe synth (host only): software renderer, parametric people, room, sensor
# model and the dataset writer.
add_library(hpe_synth STATIC
  mesh.cpp
  person.cpp
  render.cpp
  world.cpp
  sensor.cpp
  dataset.cpp
  synth_command.cpp)
target_link_libraries(hpe_synth PUBLIC hpe_tools_common)
find_package(Threads REQUIRED)
target_link_libraries(hpe_synth PUBLIC Threads::Threads)
hpe_host_target(hpe_synth)

# Haar check (needs OpenCV): detection rate of OpenCV's frontal-face cascade on
# near-frontal frames of a dataset.
find_package(OpenCV QUIET COMPONENTS core imgproc objdetect imgcodecs)
if(OpenCV_FOUND)
  add_executable(synth_haar_check haar_check.cpp)
  target_link_libraries(synth_haar_check PRIVATE hpe_tools_common ${OpenCV_LIBS})
  target_include_directories(synth_haar_check SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  hpe_host_target(synth_haar_check)
endif()
