# Tests mirror the modules: tests/<module>/ holds the tests of include/winglbm/<module>/.
# Every test states its rank count and carries a label: unit, mpi, verification, validation.
find_package(GTest QUIET)
if(NOT GTest_FOUND)
  message(FATAL_ERROR "winglbm's tests need GoogleTest: apt-get install libgtest-dev")
endif()

set(WINGLBM_MPIEXEC ${MPIEXEC_EXECUTABLE})
# The harness, not the user, deals with running as root in containers and with more ranks
# than cores on a 2-core machine.
set(WINGLBM_MPIEXEC_FLAGS --allow-run-as-root --oversubscribe --bind-to none)

add_library(winglbm_test_main STATIC support/mpi_gtest_main.cpp)
target_link_libraries(winglbm_test_main PUBLIC winglbm_core GTest::gtest PRIVATE winglbm_flags)
target_include_directories(winglbm_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# winglbm_test(name SOURCES a.cpp ... PROCESSES 1 2 4 LABELS unit [TIMEOUT s])
# builds one executable and adds one ctest per process count (name_np<N>).
function(winglbm_test name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;PROCESSES;LABELS" ${ARGN})
  if(NOT T_PROCESSES)
    set(T_PROCESSES 1)
  endif()
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE winglbm_test_main winglbm_flags)
  foreach(np ${T_PROCESSES})
    add_test(NAME ${name}_np${np}
             COMMAND ${WINGLBM_MPIEXEC} ${WINGLBM_MPIEXEC_FLAGS} -np ${np} $<TARGET_FILE:${name}>)
    set_tests_properties(${name}_np${np} PROPERTIES PROCESSORS ${np} LABELS "${T_LABELS}"
                                                    TIMEOUT ${T_TIMEOUT})
  endforeach()
endfunction()

# winglbm_cli_test(name EXPECT_RC rc EXPECT_REGEX re [PROCESSES n] LABELS l ARGS ...)
# runs the winglbm executable and checks both its exit status and its output.
function(winglbm_cli_test name)
  cmake_parse_arguments(T "" "EXPECT_RC;EXPECT_REGEX;PROCESSES" "ARGS;LABELS" ${ARGN})
  if(NOT T_PROCESSES)
    set(T_PROCESSES 1)
  endif()
  set(cmd ${WINGLBM_MPIEXEC} ${WINGLBM_MPIEXEC_FLAGS} -np ${T_PROCESSES} $<TARGET_FILE:winglbm>
          ${T_ARGS})
  string(REPLACE ";" "|" cmd "${cmd}")
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${cmd}" -DEXPECT_RC=${T_EXPECT_RC}
                   "-DEXPECT_REGEX=${T_EXPECT_REGEX}" -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}/${name}
                   -P ${WINGLBM_EXPECT_SCRIPT})
  set_tests_properties(${name} PROPERTIES PROCESSORS ${T_PROCESSES} LABELS "${T_LABELS}"
                                          TIMEOUT 300)
endfunction()

set(WINGLBM_EXPECT_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.cmake)
set(WINGLBM_INPUTS ${PROJECT_SOURCE_DIR}/inputs)
set(WINGLBM_TEST_INPUTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/inputs)

file(GLOB module_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${module_dirs})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
