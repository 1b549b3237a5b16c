# tests/daemon: the daemon's real-time infrastructure (SPSC queue, recording format,
# recorder thread, latency histogram, loop timer, RT set-up, sd_notify, signals).
#
# Built from those sources directly rather than from suspd_daemon, so these tests
# neither wait for nor break on the rest of daemon/ (tick, supervisor, main...).
set(SUSPD_RT_DIR ${PROJECT_SOURCE_DIR}/daemon/src)
set(SUSPD_RT_SOURCES
  ${SUSPD_RT_DIR}/recording.cpp ${SUSPD_RT_DIR}/recorder.cpp ${SUSPD_RT_DIR}/histogram.cpp
  ${SUSPD_RT_DIR}/loop_timer.cpp ${SUSPD_RT_DIR}/rt_setup.cpp ${SUSPD_RT_DIR}/notify.cpp
  ${SUSPD_RT_DIR}/signals.cpp)
add_library(suspd_daemon_rt STATIC ${SUSPD_RT_SOURCES})
target_include_directories(suspd_daemon_rt PUBLIC ${PROJECT_SOURCE_DIR}/daemon/include)
target_link_libraries(suspd_daemon_rt PUBLIC nlohmann_json::nlohmann_json Threads::Threads)

suspd_test(test_spsc SOURCES test_spsc.cpp spsc_threads.cpp LIBS suspd_daemon_rt LABELS unit)
suspd_test(test_recording SOURCES test_recording.cpp LIBS suspd_daemon_rt LABELS unit)
suspd_test(test_recorder SOURCES test_recorder.cpp recorder_threads.cpp LIBS suspd_daemon_rt LABELS unit)
suspd_test(test_histogram SOURCES test_histogram.cpp LIBS suspd_daemon_rt LABELS unit)
suspd_test(test_loop_timer SOURCES test_loop_timer.cpp LIBS suspd_daemon_rt LABELS unit)
suspd_test(test_notify SOURCES test_notify.cpp LIBS suspd_daemon_rt LABELS unit)
suspd_test(test_signals SOURCES test_signals.cpp LIBS suspd_daemon_rt LABELS unit)
suspd_test(test_rt_setup SOURCES test_rt_setup.cpp LIBS suspd_daemon_rt LABELS unit)

# The cross-thread tests again under ThreadSanitizer, on this one target only: its own
# Catch main and sources compiled with -fsanitize=thread, and no suspd_no_alloc (its
# malloc interposer and TSan's would fight). Skipped when the whole build already uses
# AddressSanitizer, which cannot be combined with TSan.
if(NOT SUSPD_SANITIZE OR SUSPD_SANITIZE STREQUAL "thread")
  add_executable(test_spsc_tsan
    ${PROJECT_SOURCE_DIR}/tests/support/catch_main.cpp spsc_threads.cpp recorder_threads.cpp
    ${SUSPD_RT_DIR}/recording.cpp ${SUSPD_RT_DIR}/recorder.cpp)
  target_include_directories(test_spsc_tsan PRIVATE ${PROJECT_SOURCE_DIR}/daemon/include)
  target_compile_options(test_spsc_tsan PRIVATE -fsanitize=thread -fno-omit-frame-pointer -g -O1)
  target_link_options(test_spsc_tsan PRIVATE -fsanitize=thread)
  target_link_libraries(test_spsc_tsan PRIVATE Catch2::Catch2 Threads::Threads)
  add_test(NAME spsc_tsan COMMAND test_spsc_tsan)
  set_tests_properties(spsc_tsan PROPERTIES LABELS tsan
    ENVIRONMENT "TSAN_OPTIONS=halt_on_error=1:abort_on_error=1:second_deadlock_stack=1")
endif()
