# daemon/: the suspd executable (run, sim, ...) and the suspctl client.
file(GLOB SUSPD_DAEMON_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(suspd_daemon STATIC ${SUSPD_DAEMON_LIB_SOURCES})
target_include_directories(suspd_daemon PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(suspd_daemon PUBLIC suspd_control suspd_sim suspd_drivers suspd_config
  spdlog::spdlog nlohmann_json::nlohmann_json CLI11::CLI11 Threads::Threads)
add_executable(suspd main.cpp)
target_link_libraries(suspd PRIVATE suspd_daemon)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/suspctl.cpp)
  add_executable(suspctl suspctl.cpp)
  target_link_libraries(suspctl PRIVATE suspd_daemon)
endif()
