winglbm_test(test_kinematics_flapping SOURCES test_flapping.cpp PROCESSES 1 LABELS unit)
winglbm_test(test_kinematics_revolving SOURCES test_revolving.cpp PROCESSES 1 LABELS unit)
winglbm_test(test_kinematics_translating SOURCES test_translating.cpp PROCESSES 1 LABELS unit)
