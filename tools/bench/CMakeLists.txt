# hpe bench NAME: hands over to bin/hpe-bench-NAME (programs that link OpenCV or Google
# Benchmark, which hpe itself never links). A new bench: one hpe_bench_program() here or in its
# tests folder, one line in kBenches (bench.cpp).
hpe_subcommand(bench SOURCES bench.cpp)

if(HPE_BUILD_BENCHMARKS)
  find_package(OpenCV QUIET COMPONENTS core imgproc calib3d objdetect imgcodecs)
  if(OpenCV_FOUND)
    # Engine block matcher vs OpenCV StereoBM.
    hpe_bench_program(stereo SOURCES stereo_bench.cpp LIBS hpe_stereo_tools ${OpenCV_LIBS}
                      SYSTEM_INCLUDES ${OpenCV_INCLUDE_DIRS})
    # Engine Viola-Jones vs OpenCV CascadeClassifier.
    hpe_bench_program(detect SOURCES detect_bench.cpp LIBS hpe_tools_cascade ${OpenCV_LIBS}
                      SYSTEM_INCLUDES ${OpenCV_INCLUDE_DIRS})
  else()
    message(STATUS "OpenCV not found: hpe-bench-stereo and hpe-bench-detect are not built")
  endif()
endif()

# hpe bench board: a script (bin/hpe-bench-board) that runs a cross build's hpe under qemu-user
# with the instruction-marking plugin (lib/hpe-insn-marks.so). The plugin is loaded by qemu on
# this machine: built natively, never with sanitizers.
if(NOT CMAKE_CROSSCOMPILING AND NOT HPE_SANITIZE AND NOT HPE_FUZZ)
  add_library(hpe_insn_marks MODULE board/insn_marks.c)
  set_target_properties(hpe_insn_marks PROPERTIES PREFIX "" OUTPUT_NAME hpe-insn-marks
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib C_VISIBILITY_PRESET hidden)
  configure_file(board/board_bench.sh ${CMAKE_BINARY_DIR}/bin/hpe-bench-board COPYONLY
                 FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ
                 WORLD_EXECUTE)
endif()
