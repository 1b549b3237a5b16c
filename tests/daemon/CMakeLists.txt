# tests/daemon: the daemon's real-time infrastructure (SPSC queue, recording format,
# recorder thread, latency histogram, loop timer, RT set-up, sd_notify, signals).
#
#
# Linked against the rooms they test: realtime (queue, histogram, timer, RT set-up),
# recording (format, recorder) and service (sd_notify, signals).
set(SUSPD_RT_LIBS suspd_realtime suspd_recording suspd_service)
suspd_test(test_spsc SOURCES test_spsc.cpp spsc_threads.cpp LIBS ${SUSPD_RT_LIBS} LABELS unit)
suspd_test(test_recording SOURCES test_recording.cpp test_recording_disk.cpp test_recording_fuzz.cpp
           test_recording_info.cpp test_record_fields.cpp LIBS ${SUSPD_RT_LIBS} LABELS unit)
suspd_test(test_recorder SOURCES test_recorder.cpp recorder_threads.cpp test_recording_health.cpp LIBS ${SUSPD_RT_LIBS} LABELS unit)
suspd_test(test_histogram SOURCES test_histogram.cpp LIBS ${SUSPD_RT_LIBS} LABELS unit)
suspd_test(test_loop_timer SOURCES test_loop_timer.cpp LIBS ${SUSPD_RT_LIBS} LABELS unit)
suspd_test(test_notify SOURCES test_notify.cpp LIBS ${SUSPD_RT_LIBS} LABELS unit)
suspd_test(test_signals SOURCES test_signals.cpp test_instance_lock.cpp LIBS ${SUSPD_RT_LIBS} LABELS unit)
suspd_test(test_rt_setup SOURCES test_rt_setup.cpp test_startup_checks.cpp LIBS ${SUSPD_RT_LIBS} LABELS unit)

# Recordings made by the C++ writer, for readers in other languages and the fuzz seeds;
# the Python reader (tools/suspd_recording.py) must decode them exactly as RecordingReader
# does, and `suspd recording info` must agree. Debian's python3 (python3-numpy).
add_executable(make_recordings make_recordings.cpp)
target_link_libraries(make_recordings PRIVATE suspd_service)
find_program(SUSPD_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(SUSPD_SYSTEM_PYTHON3 python3)
if(SUSPD_SYSTEM_PYTHON3)
  add_test(NAME "the Python reader decodes every field of every tick as the C++ reader does, resyncing past a corrupt block"
    COMMAND ${SUSPD_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_python_reader.py $<TARGET_FILE:make_recordings>
      $<TARGET_FILE:suspd> ${PROJECT_SOURCE_DIR}/tools ${CMAKE_CURRENT_BINARY_DIR}/python-reader)
  set_tests_properties("the Python reader decodes every field of every tick as the C++ reader does, resyncing past a corrupt block"
    PROPERTIES LABELS unit)
endif()

# The cross-thread tests again under ThreadSanitizer, on this one target only: its own
# Catch main and sources compiled with -fsanitize=thread, and no suspd_no_alloc (its
# malloc interposer and TSan's would fight). Skipped when the whole build already uses
# AddressSanitizer, which cannot be combined with TSan.
if(NOT SUSPD_SANITIZE OR SUSPD_SANITIZE STREQUAL "thread")
  file(GLOB _recording_src CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/daemon/recording/src/*.cpp)
  # The threads need the writer, the reader and the recorder; the rest of the room (field
  # table, exports, info, replay input) is single-threaded and needs control/ and drivers/.
  list(FILTER _recording_src INCLUDE REGEX "/(recording_writer|recording_reader|recording_format|recorder)\\.cpp$")
  add_executable(test_spsc_tsan
    ${PROJECT_SOURCE_DIR}/tests/support/catch_main.cpp spsc_threads.cpp recorder_threads.cpp
    ${_recording_src})
  target_include_directories(test_spsc_tsan PRIVATE ${PROJECT_SOURCE_DIR}/daemon/realtime/include
    ${PROJECT_SOURCE_DIR}/daemon/recording/include)
  target_compile_options(test_spsc_tsan PRIVATE -fsanitize=thread -fno-omit-frame-pointer -g -O1)
  target_link_options(test_spsc_tsan PRIVATE -fsanitize=thread)
  target_link_libraries(test_spsc_tsan PRIVATE Catch2::Catch2 nlohmann_json::nlohmann_json Threads::Threads ZLIB::ZLIB)
  add_test(NAME spsc_tsan COMMAND test_spsc_tsan)
  set_tests_properties(spsc_tsan PROPERTIES LABELS tsan
    ENVIRONMENT "TSAN_OPTIONS=halt_on_error=1:abort_on_error=1:second_deadlock_stack=1")
endif()
