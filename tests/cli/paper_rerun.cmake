# `tunebench paper --out DIR` into a folder that holds an earlier run replaces it whole (no file of the
# earlier run survives, no staging folder is left), and refuses a folder it did not write.
#   cmake -DEXE=tunebench -DDIR=dir -P paper_rerun.cmake
set(args --seeds 1 --no-plots --stage1-solver firefly:preset=paper,max_generations=1
         --solver firefly:preset=paper,max_generations=1)
file(REMOVE_RECURSE ${DIR})
file(MAKE_DIRECTORY ${DIR})
execute_process(COMMAND ${EXE} paper --out run ${args} RESULT_VARIABLE status OUTPUT_QUIET ERROR_VARIABLE err
                WORKING_DIRECTORY ${DIR})
if(NOT status EQUAL 0)
  message(FATAL_ERROR "first run failed (${status}): ${err}")
endif()
file(WRITE ${DIR}/run/stale_from_earlier_run.csv "stale\n")
execute_process(COMMAND ${EXE} paper --out run ${args} RESULT_VARIABLE status OUTPUT_QUIET ERROR_VARIABLE err
                WORKING_DIRECTORY ${DIR})
if(NOT status EQUAL 0)
  message(FATAL_ERROR "second run failed (${status}): ${err}")
endif()
if(EXISTS ${DIR}/run/stale_from_earlier_run.csv OR NOT EXISTS ${DIR}/run/table2.csv)
  message(FATAL_ERROR "the second run did not replace the first one whole")
endif()
file(GLOB left RELATIVE ${DIR} ${DIR}/* ${DIR}/.*)
if(NOT left STREQUAL "run")
  message(FATAL_ERROR "left next to the output folder: ${left} (expected only run)")
endif()
# A folder that is not a paper run is refused and left as it is.
file(MAKE_DIRECTORY ${DIR}/mine)
file(WRITE ${DIR}/mine/notes.txt "my notes\n")
execute_process(COMMAND ${EXE} paper --out mine ${args} RESULT_VARIABLE status OUTPUT_QUIET ERROR_VARIABLE err
                WORKING_DIRECTORY ${DIR})
if(NOT status EQUAL 2 OR NOT err MATCHES "refusing to replace it")
  message(FATAL_ERROR "a foreign folder was not refused (${status}): ${err}")
endif()
if(NOT EXISTS ${DIR}/mine/notes.txt)
  message(FATAL_ERROR "the foreign folder was changed")
endif()
