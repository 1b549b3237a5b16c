# daemon/: everything above the physics and the card, in rooms whose dependencies point
# one way (top to bottom):
#   commands/   suspd (main + one file per subcommand) and suspctl
#   offline/    flat-out runs on the simulated bench (suspd sim)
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
suspd_room(recording DEPS suspd_realtime nlohmann_json::nlohmann_json Threads::Threads)
suspd_room(protocol DEPS nlohmann_json::nlohmann_json)
suspd_room(service DEPS suspd_realtime suspd_recording suspd_protocol suspd_config suspd_drivers
  spdlog::spdlog Threads::Threads)
suspd_room(offline DEPS suspd_realtime suspd_config suspd_sim)

add_executable(suspd commands/main.cpp commands/run_command.cpp commands/sim_command.cpp
  commands/safe_output_command.cpp)
target_link_libraries(suspd PRIVATE suspd_service suspd_offline CLI11::CLI11)
add_executable(suspctl commands/suspctl.cpp)
target_link_libraries(suspctl PRIVATE suspd_protocol suspd_control CLI11::CLI11)
