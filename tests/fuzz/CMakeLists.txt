# Fuzz targets of the config loaders, the --set/request override path, the control
# protocol, the recording reader with `recording info`'s summary and tune's/identify's
# argument parsers (libFuzzer, clang, ASan + UBSan).
#
# Two ways in:
# - from suspd's own build (tests/CMakeLists.txt adds this room): registers CTest tests,
#   label `fuzz`, that run run_fuzz.sh. The script builds this directory *standalone* with
#   clang in <build>/fuzz-clang (only control, sim, drivers, config and the targets), so
#   the main build keeps its compiler and flags.
# - standalone (what run_fuzz.sh does): cmake -S tests/fuzz -B DIR with CXX=clang++.
cmake_minimum_required(VERSION 3.25)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(suspd_fuzz LANGUAGES CXX)
  get_filename_component(SUSPD_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
  option(SUSPD_FUZZ "Build the fuzz targets" ON)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "the fuzz targets need clang (libFuzzer): configure with CXX=clang++")
  endif()
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
  endif()
  # Every library is instrumented (coverage for libFuzzer, ASan, UBSan); any UB aborts.
  set(SUSPD_FUZZ_SAN address,undefined)
  add_compile_options(-fsanitize=${SUSPD_FUZZ_SAN},fuzzer-no-link -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=${SUSPD_FUZZ_SAN})
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)
  find_package(yaml-cpp REQUIRED)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(COMEDI REQUIRED IMPORTED_TARGET comedilib)
  find_package(Threads REQUIRED)
  add_subdirectory(${SUSPD_ROOT}/control control)
  # sim/ as its CMakeLists builds it, less plant.cpp: no loader needs the plant (only the
  # SimDaq does), and clang 14 rejects that file's `noexcept __attribute__((always_inline))
  # ->` lambda. Should a loader ever need the plant, the link says so.
  file(GLOB SUSPD_FUZZ_SIM_SOURCES CONFIGURE_DEPENDS ${SUSPD_ROOT}/sim/src/*.cpp)
  list(FILTER SUSPD_FUZZ_SIM_SOURCES EXCLUDE REGEX "/plant\\.cpp$")
  add_library(suspd_sim STATIC ${SUSPD_FUZZ_SIM_SOURCES})
  target_include_directories(suspd_sim PUBLIC ${SUSPD_ROOT}/sim/include)
  add_subdirectory(${SUSPD_ROOT}/drivers drivers)
  add_subdirectory(${SUSPD_ROOT}/config config)
  # The control socket's protocol (daemon/protocol), as daemon/CMakeLists builds that room.
  find_package(nlohmann_json 3 REQUIRED)
  file(GLOB SUSPD_FUZZ_PROTOCOL_SOURCES CONFIGURE_DEPENDS ${SUSPD_ROOT}/daemon/protocol/src/*.cpp)
  add_library(suspd_protocol STATIC ${SUSPD_FUZZ_PROTOCOL_SOURCES})
  target_include_directories(suspd_protocol PUBLIC ${SUSPD_ROOT}/daemon/protocol/include)
  target_link_libraries(suspd_protocol PUBLIC nlohmann_json::nlohmann_json)
  # The recording room's reading side, as daemon/CMakeLists builds it, without the writer
  # thread (recorder.cpp); the tick record's enum names come from realtime's loop_state.cpp.
  add_library(suspd_recording_read STATIC
    ${SUSPD_ROOT}/daemon/recording/src/recording_format.cpp ${SUSPD_ROOT}/daemon/recording/src/recording_reader.cpp
    ${SUSPD_ROOT}/daemon/recording/src/recording_info.cpp ${SUSPD_ROOT}/daemon/recording/src/record_fields.cpp
    ${SUSPD_ROOT}/daemon/recording/src/replay_input.cpp ${SUSPD_ROOT}/daemon/realtime/src/loop_state.cpp)
  target_include_directories(suspd_recording_read PUBLIC ${SUSPD_ROOT}/daemon/recording/include
    ${SUSPD_ROOT}/daemon/realtime/include)
  find_package(ZLIB REQUIRED)
  target_link_libraries(suspd_recording_read PUBLIC suspd_control suspd_drivers nlohmann_json::nlohmann_json ZLIB::ZLIB)
  if(SUSPD_FUZZ)
    # suspd tune's and identify's argument parsers: one file of the tuning room, on control/.
    add_executable(fuzz_tune_args fuzz_tune_args.cpp ${SUSPD_ROOT}/daemon/tuning/src/tune_args.cpp)
    target_include_directories(fuzz_tune_args PRIVATE ${SUSPD_ROOT}/daemon/tuning/include)
    target_link_libraries(fuzz_tune_args PRIVATE suspd_control)
    target_link_options(fuzz_tune_args PRIVATE -fsanitize=fuzzer)
    add_executable(fuzz_recording fuzz_recording.cpp)
    target_link_libraries(fuzz_recording PRIVATE suspd_recording_read)
    target_link_options(fuzz_recording PRIVATE -fsanitize=fuzzer)
    foreach(target fuzz_config_loader fuzz_overrides fuzz_protocol)
      add_executable(${target} ${target}.cpp)
      target_link_libraries(${target} PRIVATE suspd_config suspd_protocol)
      target_link_options(${target} PRIVATE -fsanitize=fuzzer)
      target_compile_definitions(${target} PRIVATE SUSPD_SOURCE_DIR="${SUSPD_ROOT}")
    endforeach()
    # `suspd web`'s parsers of what a browser sends: the command whitelist (on the protocol)
    # and web.listen with the Host check (on config), single files of the web room.
    add_executable(fuzz_web_command fuzz_web_command.cpp ${SUSPD_ROOT}/daemon/web/src/command_whitelist.cpp)
    target_include_directories(fuzz_web_command PRIVATE ${SUSPD_ROOT}/daemon/web/include)
    target_link_libraries(fuzz_web_command PRIVATE suspd_protocol)
    target_link_options(fuzz_web_command PRIVATE -fsanitize=fuzzer)
    add_executable(fuzz_web_listen fuzz_web_listen.cpp ${SUSPD_ROOT}/daemon/web/src/request_guard.cpp)
    target_include_directories(fuzz_web_listen PRIVATE ${SUSPD_ROOT}/daemon/web/include)
    target_link_libraries(fuzz_web_listen PRIVATE suspd_config)
    target_link_options(fuzz_web_listen PRIVATE -fsanitize=fuzzer)
  endif()
  return()
endif()

# Inside suspd's build: register the runs.
find_program(SUSPD_CLANGXX clang++)
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang" OR SUSPD_CLANGXX)
  set(_suspd_fuzz_default ON)
else()
  set(_suspd_fuzz_default OFF)
endif()
option(SUSPD_FUZZ "Run the config fuzz targets (needs clang and libclang-rt-14-dev)" ${_suspd_fuzz_default})
if(NOT SUSPD_FUZZ)
  return()
endif()
set(SUSPD_FUZZ_SECONDS 30 CACHE STRING "Seconds each fuzz target runs under CTest")
set(_fuzz_script ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh)
set(_fuzz_build ${CMAKE_BINARY_DIR}/fuzz-clang)
# One build for both targets (a fixture), then each target replays its corpus and fuzzes.
add_test(NAME fuzz_build COMMAND ${_fuzz_script} ${_fuzz_build} --build)
set_tests_properties(fuzz_build PROPERTIES LABELS fuzz FIXTURES_SETUP suspd_fuzz_build TIMEOUT 1800)
foreach(target fuzz_config_loader fuzz_overrides fuzz_protocol fuzz_recording fuzz_tune_args)
  add_test(NAME ${target} COMMAND ${_fuzz_script} ${_fuzz_build} ${target} ${SUSPD_FUZZ_SECONDS})
  set_tests_properties(${target} PROPERTIES LABELS fuzz FIXTURES_REQUIRED suspd_fuzz_build TIMEOUT 600)
endforeach()
foreach(target fuzz_web_command fuzz_web_listen)
  add_test(NAME ${target} COMMAND ${_fuzz_script} ${_fuzz_build} ${target} ${SUSPD_FUZZ_SECONDS})
  set_tests_properties(${target} PROPERTIES LABELS fuzz FIXTURES_REQUIRED suspd_fuzz_build TIMEOUT 600)
endforeach()
