winglbm_test(test_poiseuille SOURCES test_poiseuille.cpp PROCESSES 1 2 LABELS verification mpi)
winglbm_test(test_taylor_green SOURCES test_taylor_green.cpp PROCESSES 1 2 4
             LABELS verification mpi)
winglbm_test(test_sphere_array_stokes SOURCES test_sphere_array_stokes.cpp sphere_flows.cpp
             PROCESSES 2 LABELS verification mpi)
winglbm_test(test_sphere_drag SOURCES test_sphere_drag.cpp sphere_flows.cpp PROCESSES 2
             LABELS validation TIMEOUT 3600)
# The falling sphere from rest against the added mass and Basset history (seconds).
winglbm_test(test_falling_sphere_start SOURCES test_falling_sphere_start.cpp PROCESSES 1 2
             LABELS verification mpi)
# The falling sphere's terminal velocity at Re 20 and 100 (about 20 minutes on 2 cores).
add_test(NAME validation_falling_sphere
         COMMAND ${PROJECT_SOURCE_DIR}/jobs/validate_falling_sphere.sh
                 ${CMAKE_CURRENT_BINARY_DIR}/validation_falling_sphere)
set_tests_properties(validation_falling_sphere PROPERTIES PROCESSORS 2 LABELS validation
                     TIMEOUT 7200 ENVIRONMENT WINGLBM_BIN=$<TARGET_FILE:winglbm>)
