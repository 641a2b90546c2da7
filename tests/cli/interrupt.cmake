# An interrupt during a tunebench command: exit 128 + signal, the child process stopped, no partial
# file or staging folder left, the earlier output unchanged.
#   cmake -DDRIVER=interrupt_driver -DEXE=tunebench -DDIR=dir -DCASE=paper_plot|paper_plot_ctrl_c|paper_compute|csv -P interrupt.cmake
file(REMOVE_RECURSE ${DIR})
file(MAKE_DIRECTORY ${DIR})
set(tiny --seeds 1 --stage1-solver firefly:preset=paper,max_generations=1 --solver firefly:preset=paper,max_generations=1)

function(run_driver)
  execute_process(COMMAND ${DRIVER} ${ARGN} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err
                  WORKING_DIRECTORY ${DIR})
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "interrupt test failed (${status})\n${out}\n${err}")
  endif()
  if(NOT err MATCHES "tunebench: interrupted by SIG")
    message(FATAL_ERROR "no interrupt message\n${out}\n${err}")
  endif()
endfunction()

function(expect_only name)
  file(GLOB left RELATIVE ${DIR} ${DIR}/* ${DIR}/.*)
  if(NOT left STREQUAL "${name}")
    message(FATAL_ERROR "left in ${DIR}: ${left} (expected only ${name})")
  endif()
endfunction()

if(CASE MATCHES "^paper")
  execute_process(COMMAND ${EXE} paper --out run --no-plots ${tiny} RESULT_VARIABLE status OUTPUT_QUIET ERROR_QUIET
                  WORKING_DIRECTORY ${DIR})
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "the earlier run failed (${status})")
  endif()
  file(WRITE ${DIR}/run/earlier.txt "from the earlier run\n")
  file(READ ${DIR}/run/table2.csv table2_before)
  if(CASE STREQUAL "paper_plot")
    # SIGINT to tunebench alone while the plotting script runs: tunebench must stop the script.
    run_driver(INT child 130 -- ${EXE} paper --out run ${tiny})
  elseif(CASE STREQUAL "paper_plot_ctrl_c")
    # Ctrl-C in a terminal: SIGINT to tunebench and the script at once; the script dies by itself and
    # tunebench must not go on to swap the unfinished run in.
    run_driver(INT-group child 130 -- ${EXE} paper --out run ${tiny})
  else()
    # SIGTERM (a batch scheduler) during the computation, once the staging folder exists.
    run_driver(TERM path:.run.tmp- 143 -- ${EXE} paper --out run --seeds 3 --no-plots)
  endif()
  file(READ ${DIR}/run/table2.csv table2_after)
  if(NOT EXISTS ${DIR}/run/earlier.txt OR NOT table2_before STREQUAL table2_after)
    message(FATAL_ERROR "the earlier run was changed by the interrupted one")
  endif()
  expect_only(run)
elseif(CASE STREQUAL "csv")
  # Ctrl-C while a large CSV is being written: the temporary file goes, the earlier file stays.
  file(WRITE ${DIR}/x.csv "earlier\n")
  run_driver(INT path:.x.csv.tmp- 130 -- ${EXE} trajectory --poly7 --set grid_step_s=2e-6 --csv x.csv)
  file(READ ${DIR}/x.csv content)
  if(NOT content STREQUAL "earlier\n")
    message(FATAL_ERROR "x.csv was changed by the interrupted write")
  endif()
  expect_only(x.csv)
else()
  message(FATAL_ERROR "unknown CASE ${CASE}")
endif()
