winglbm_test(test_body_free_body SOURCES test_free_body.cpp PROCESSES 1 LABELS unit)
