# daemon/: everything above the physics and the card, in rooms whose dependencies point
# one way (top to bottom):
#   commands/   suspd (main + one file per subcommand) and suspctl
#   tuning/     model-based tuning: identify the bench from recordings, tune gains on it
#   offline/    flat-out runs on the simulated bench (suspd sim), replay, report
#   service/    what surrounds the loop in `suspd run`: socket server, loop commands,
#               sd_notify, signals, RT set-up, the DAQ backend, the Daemon itself
#   protocol/   the control socket's wire protocol and its client (all suspctl links)
#   recording/  the recording format, writer, reader and recorder thread
#   realtime/   the loop: tick, supervisor, pipeline, rt_loop, timer, queues. It knows
#               nothing of sockets, files or the command line.
function(suspd_room name)
  cmake_parse_arguments(R "" "" "DEPS" ${ARGN})
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/src/*.cpp)
  add_library(suspd_${name} STATIC ${_src})
  target_include_directories(suspd_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/${name}/include)
  target_link_libraries(suspd_${name} PUBLIC ${R_DEPS})
endfunction()

suspd_room(realtime DEPS suspd_control suspd_drivers suspd_config Threads::Threads)
suspd_room(recording DEPS suspd_realtime nlohmann_json::nlohmann_json Threads::Threads PkgConfig::MATIO ZLIB::ZLIB)
suspd_room(protocol DEPS nlohmann_json::nlohmann_json)
suspd_room(service DEPS suspd_realtime suspd_recording suspd_protocol suspd_config suspd_drivers
  spdlog::spdlog Threads::Threads)
suspd_room(offline DEPS suspd_realtime suspd_recording suspd_service suspd_config suspd_sim yaml-cpp)
suspd_room(tuning DEPS suspd_offline suspd_recording suspd_config suspd_sim PkgConfig::NLOPT Threads::Threads)

add_executable(suspd commands/main.cpp commands/run_command.cpp commands/sim_command.cpp
  commands/safe_output_command.cpp commands/recording_command.cpp commands/replay_command.cpp
  commands/report_command.cpp commands/export_command.cpp commands/identify_command.cpp
  commands/tune_command.cpp commands/experiment_command.cpp)
target_link_libraries(suspd PRIVATE suspd_service suspd_offline suspd_tuning CLI11::CLI11)
add_executable(suspctl commands/suspctl.cpp)
target_link_libraries(suspctl PRIVATE suspd_protocol suspd_control CLI11::CLI11)

# The build id every recording's header carries (recording/src/build_info.cpp): git describe
# as of configure time, the compiler and the build type.
execute_process(COMMAND git describe --always --dirty --tags WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  OUTPUT_VARIABLE SUSPD_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE _git_rc)
if(NOT _git_rc EQUAL 0 OR SUSPD_GIT_DESCRIBE STREQUAL "")
  set(SUSPD_GIT_DESCRIBE unknown)
endif()
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/recording/src/build_info.cpp PROPERTIES COMPILE_DEFINITIONS
  "SUSPD_VERSION=\"${PROJECT_VERSION}\";SUSPD_GIT_DESCRIBE=\"${SUSPD_GIT_DESCRIBE}\";SUSPD_COMPILER=\"${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}\";SUSPD_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\"")
