# Runs COMMAND (a |-separated list) in WORKDIR and checks its exit status against
# EXPECT_RC and its combined output against the regular expression EXPECT_REGEX.
string(REPLACE "|" ";" cmd "${COMMAND}")
file(MAKE_DIRECTORY ${WORKDIR})
execute_process(COMMAND ${cmd} WORKING_DIRECTORY ${WORKDIR} RESULT_VARIABLE rc
                OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(all "${out}${err}")
message("${all}")
if(NOT "${rc}" STREQUAL "${EXPECT_RC}")
  message(FATAL_ERROR "exit status ${rc}, expected ${EXPECT_RC}")
endif()
if(EXPECT_REGEX AND NOT all MATCHES "${EXPECT_REGEX}")
  message(FATAL_ERROR "output does not match '${EXPECT_REGEX}'")
endif()
