# Runs `ARAPEDIT ARGS...` (ARGS separated by '|') and checks a usage error: exit status 2 and a
# message that starts "arapedit: error: ", matches EXPECT and points at the command's --help.
string(REPLACE "|" ";" ARGS "${ARGS}")
execute_process(COMMAND ${ARAPEDIT} ${ARGS} RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT result EQUAL 2)
  message(FATAL_ERROR "arapedit ${ARGS} exited with '${result}', expected 2 (a usage error):\n${out}${err}")
endif()
if(NOT "${err}" MATCHES "^arapedit: error: ${EXPECT}")
  message(FATAL_ERROR "arapedit ${ARGS}: the message does not start 'arapedit: error: ${EXPECT}':\n${err}")
endif()
if(NOT "${err}" MATCHES "Run 'arapedit [a-z ]+ --help' for the options")
  message(FATAL_ERROR "arapedit ${ARGS}: the message does not point at --help:\n${err}")
endif()
