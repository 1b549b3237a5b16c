# cmake -DCMD=a|b|c -DEXPECT_RC=N -DREGEX=R -P expect_exit.cmake: runs CMD (arguments split at
# '|'), passes when it exits N and its output (stdout and stderr) matches R.
string(REPLACE "|" ";" _cmd "${CMD}")
execute_process(COMMAND ${_cmd} RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _err)
if(NOT _rc STREQUAL "${EXPECT_RC}")
  message(FATAL_ERROR "exit ${_rc}, expected ${EXPECT_RC}\n${_out}${_err}")
endif()
if(NOT "${_out}${_err}" MATCHES "${REGEX}")
  message(FATAL_ERROR "output does not match '${REGEX}':\n${_out}${_err}")
endif()
