winglbm_test(test_analysis_qcriterion SOURCES test_qcriterion.cpp PROCESSES 1 2 4
             LABELS unit mpi)
winglbm_test(test_analysis_coefficients SOURCES test_coefficients.cpp PROCESSES 1 LABELS unit)
winglbm_test(test_analysis_thrust_sign SOURCES test_thrust_sign.cpp PROCESSES 1 2
             LABELS verification mpi)
