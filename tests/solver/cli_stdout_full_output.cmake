# `arapedit deform` with its stdout on /dev/full must fail (status 1) before it writes its mesh:
# a command whose report was lost is no success, and its output must not appear as if it were.
file(REMOVE ${OUTPUT})
execute_process(COMMAND ${ARAPEDIT} deform ${MESH} --constraints ${CONSTRAINTS} -o ${OUTPUT}
                OUTPUT_FILE /dev/full RESULT_VARIABLE result ERROR_VARIABLE err)
if(NOT result EQUAL 1)
  message(FATAL_ERROR "deform with stdout on /dev/full exited with '${result}', expected 1:\n${err}")
endif()
if(NOT err MATCHES "cannot write the standard output: .*; ${OUTPUT} is not written")
  message(FATAL_ERROR "deform with stdout on /dev/full did not say so:\n${err}")
endif()
if(EXISTS ${OUTPUT})
  message(FATAL_ERROR "deform with stdout on /dev/full wrote ${OUTPUT} all the same")
endif()
