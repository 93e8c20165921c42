# hpe train's exit codes: --help 0, every kind of bad usage 2 (DESIGN.md 7).
#   cmake -DHPE=path/to/hpe -DDIR=scratch/dir -P train_usage.cmake
foreach(v HPE DIR)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "train_usage.cmake: -D${v}=... is required")
  endif()
endforeach()
execute_process(COMMAND ${HPE} train --help RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "usage: hpe train DATASET\\.\\.\\. -o MODEL\\.blob")
  message(FATAL_ERROR "hpe train --help: exit ${rc}, output: ${out}${err}")
endif()
file(MAKE_DIRECTORY ${DIR})
set(cases
  "train"
  "train ${DIR}"
  "train ${DIR} -o ${DIR}/m.blob --variant colour"
  "train ${DIR} -o ${DIR}/m.blob --hidden 0"
  "train ${DIR} -o ${DIR}/m.blob --hidden 129"
  "train ${DIR} -o ${DIR}/m.blob --split sideways"
  "train ${DIR} -o ${DIR}/m.blob --split 3:"
  "train ${DIR} -o ${DIR}/m.blob --split 5:1"
  "train ${DIR} -o ${DIR}/m.blob --angles pan,yaw"
  "train ${DIR} -o ${DIR}/m.blob --angles pan,pan"
  "train ${DIR} -o ${DIR}/m.blob --method magic"
  "train ${DIR} -o ${DIR}/m.blob --epochs 0"
  "train ${DIR} -o ${DIR}/m.blob --seed -1"
  "train ${DIR} -o ${DIR}/m.blob --frobnicate"
  "train ${DIR} -o ${DIR}/m.blob --curve ${DIR}/c.png --report ${DIR}/c.csv"
  "train ${DIR} -o ${DIR}/m.blob --predictions ${DIR}/./m.blob"
  "train ${DIR} -o ${DIR}/m.blob --motion-from ${DIR},")
foreach(c IN LISTS cases)
  separate_arguments(args UNIX_COMMAND "${c}")
  execute_process(COMMAND ${HPE} ${args} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 2)
    message(FATAL_ERROR "hpe ${c}: exit ${rc}, want 2 (bad usage): ${err}")
  endif()
  if(NOT err MATCHES "hpe train: ")
    message(FATAL_ERROR "hpe ${c}: no message on stderr: ${err}")
  endif()
endforeach()
# A directory that is not a dataset is a failure (1), not bad usage.
execute_process(COMMAND ${HPE} train ${DIR} -o ${DIR}/m.blob --quiet RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR EXISTS ${DIR}/m.blob)
  message(FATAL_ERROR "hpe train on a non-dataset: exit ${rc} (want 1, and no blob): ${err}")
endif()
message(STATUS "hpe train: --help 0, bad usage 2, no dataset 1: ok")
