suspd_test(test_config SOURCES test_config_errors.cpp test_scenarios.cpp LIBS suspd_config LABELS unit)
