# Writes OUT (a header defining WINGLBM_CODE_VERSION) from `git describe` of SOURCE_DIR, run at
# every build; the file is rewritten only when the version changed, so nothing rebuilds needlessly.
execute_process(COMMAND git -C "${SOURCE_DIR}" describe --always --dirty --tags
                OUTPUT_VARIABLE version OUTPUT_STRIP_TRAILING_WHITESPACE
                RESULT_VARIABLE status ERROR_QUIET)
if(NOT status EQUAL 0 OR version STREQUAL "")
  set(version "${FALLBACK} (not a git checkout)")
endif()
set(text "#pragma once\n#define WINGLBM_CODE_VERSION \"${version}\"\n")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
endif()
if(NOT "${old}" STREQUAL "${text}")
  file(WRITE "${OUT}" "${text}")
endif()
