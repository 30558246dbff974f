# `arapedit session info SESSION` with its stdout on /dev/full must fail (status 1) and say so.
execute_process(COMMAND ${ARAPEDIT} session info ${SESSION} OUTPUT_FILE /dev/full
                RESULT_VARIABLE result ERROR_VARIABLE err)
if(NOT result EQUAL 1)
  message(FATAL_ERROR "session info with stdout on /dev/full exited with '${result}', expected 1:\n${err}")
endif()
if(NOT err MATCHES "arapedit: error: cannot write the standard output")
  message(FATAL_ERROR "session info with stdout on /dev/full did not say so:\n${err}")
endif()
