# Error messages quote only a short, escaped excerpt of the input: a trajectory CSV whose header is one
# 1 MB line, and a spec with a terminal escape character, give messages of a few hundred bytes at most.
#   cmake -DEXE=tunebench -DDIR=dir -P long_input.cmake
file(REMOVE_RECURSE ${DIR})
file(MAKE_DIRECTORY ${DIR})
string(REPEAT "x" 1000000 long)
file(WRITE ${DIR}/long.csv "t,q,v,${long}\n0,0,0,0\n")
execute_process(COMMAND ${EXE} simulate --trajectory ${DIR}/long.csv RESULT_VARIABLE status OUTPUT_VARIABLE out
                ERROR_VARIABLE err)
string(LENGTH "${err}" n)
if(NOT status EQUAL 2 OR NOT err MATCHES "missing column 'a'.*got 't,q,v,xxxx[x]*'\\.\\.\\. \\(1000006 bytes\\)" OR n GREATER 600)
  message(FATAL_ERROR "exit ${status}, ${n} bytes on stderr:\n${err}")
endif()
string(ASCII 27 esc)
execute_process(COMMAND ${EXE} solve --problem "sph${esc}[31mere" --solver firefly RESULT_VARIABLE status
                OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status EQUAL 2 OR NOT err MATCHES "unknown problem 'sph\\\\x1b\\[31mere'" OR err MATCHES "${esc}")
  message(FATAL_ERROR "exit ${status}, the escape character was not escaped:\n${err}")
endif()
