ehs_add_test(config_tests SOURCES config_loader_test.cpp LIBS ehs_config LABELS unit)
