suspd_test(test_identify SOURCES test_identify.cpp LIBS suspd_tuning LABELS identify)
target_include_directories(test_identify PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
