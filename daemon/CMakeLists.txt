# daemon/: everything above the physics and the card, in rooms whose dependencies point
# one way (top to bottom):
#   commands/   suspd (main + one file per subcommand) and suspctl
#   web/        `suspd web`: the browser's scope and gain panel, a separate unprivileged
#               process in front of the control socket (the loop never parses HTTP)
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
# The web page's server library: cpp-httplib as Debian builds it (a compiled library; its
# pkg-config flags select the same TLS/compression build the library was made with).
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
suspd_room(web DEPS suspd_protocol suspd_config suspd_control nlohmann_json::nlohmann_json spdlog::spdlog
  PkgConfig::HTTPLIB Threads::Threads)
# The page's files compiled in (web/assets.hpp): C's three and uPlot's two from node_modules,
# which tools/setup-debian.sh installs (npm ci).
set(SUSPD_UPLOT_DIR ${PROJECT_SOURCE_DIR}/node_modules/uplot/dist)
if(NOT EXISTS ${SUSPD_UPLOT_DIR}/uPlot.iife.min.js OR NOT EXISTS ${SUSPD_UPLOT_DIR}/uPlot.min.css)
  message(FATAL_ERROR "${SUSPD_UPLOT_DIR} has no uPlot: run tools/setup-debian.sh (it installs the npm packages: npm ci)")
endif()
set(_web_assets ${CMAKE_CURRENT_SOURCE_DIR}/web/assets)
set(_web_files
  "/|index.html|${_web_assets}/index.html"
  "/app.js|app.js|${_web_assets}/app.js"
  "/app.css|app.css|${_web_assets}/app.css"
  "/vendor/uPlot.iife.min.js|uPlot.iife.min.js|${SUSPD_UPLOT_DIR}/uPlot.iife.min.js"
  "/vendor/uPlot.min.css|uPlot.min.css|${SUSPD_UPLOT_DIR}/uPlot.min.css")
set(_web_inputs)
foreach(f IN LISTS _web_files)
  string(REGEX REPLACE "^.*\\|" "" _p "${f}")
  list(APPEND _web_inputs ${_p})
endforeach()
set(_web_out ${CMAKE_CURRENT_BINARY_DIR}/web/embedded_assets.cpp)
# The list travels in a file: a ;-list does not survive a custom command's arguments.
set(_web_list ${CMAKE_CURRENT_BINARY_DIR}/web/embedded_assets_list.cmake)
file(CONFIGURE OUTPUT ${_web_list} CONTENT "set(FILES [==[@_web_files@]==])\n" @ONLY)
add_custom_command(OUTPUT ${_web_out}
  COMMAND ${CMAKE_COMMAND} -DOUT=${_web_out} -DLIST=${_web_list} -P ${CMAKE_CURRENT_SOURCE_DIR}/web/embed_assets.cmake
  DEPENDS ${_web_inputs} ${_web_list} ${CMAKE_CURRENT_SOURCE_DIR}/web/embed_assets.cmake
  COMMENT "Embedding the web page's files" VERBATIM)
target_sources(suspd_web PRIVATE ${_web_out})

suspd_room(tuning DEPS suspd_offline suspd_recording suspd_config suspd_sim PkgConfig::NLOPT Threads::Threads)

add_executable(suspd commands/main.cpp commands/run_command.cpp commands/sim_command.cpp
  commands/safe_output_command.cpp commands/recording_command.cpp commands/replay_command.cpp
  commands/report_command.cpp commands/export_command.cpp commands/identify_command.cpp
  commands/tune_command.cpp commands/experiment_command.cpp commands/web_command.cpp)
target_link_libraries(suspd PRIVATE suspd_service suspd_offline suspd_tuning suspd_web CLI11::CLI11)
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
