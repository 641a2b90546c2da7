# The plotting script gets its paths as arguments, never through a shell: a folder name with quotes
# and shell syntax runs nothing and still gets its figures.
#   cmake -DEXE=tunebench -DDIR=dir -P paper_no_shell.cmake
file(REMOVE_RECURSE ${DIR})
file(MAKE_DIRECTORY ${DIR})
set(out "O'Brien's run' $(touch PWNED) `touch PWNED` '") # no ';': CMake would split the list
execute_process(COMMAND ${EXE} paper --out ${out} --seeds 1 --stage1-solver firefly:preset=paper,max_generations=1
                        --solver firefly:preset=paper,max_generations=1
                RESULT_VARIABLE status OUTPUT_VARIABLE stdout ERROR_VARIABLE err WORKING_DIRECTORY ${DIR})
if(NOT status EQUAL 0)
  message(FATAL_ERROR "paper failed (${status})\n${stdout}\n${err}")
endif()
if(EXISTS ${DIR}/PWNED)
  message(FATAL_ERROR "a shell ran part of the --out path")
endif()
foreach(f table2.csv fig6_position_error.png fig8_control_signal.svg)
  if(NOT EXISTS "${DIR}/${out}/${f}")
    message(FATAL_ERROR "missing '${out}/${f}'\n${stdout}\n${err}")
  endif()
endforeach()
