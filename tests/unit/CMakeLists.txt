fluidbed_add_test_suite(unit SOURCES test_common.cpp test_text.cpp LIBRARIES fluidbed_common)
