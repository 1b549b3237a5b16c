# config/: the YAML files users edit, and the loader with its schema (file:line errors).
file(GLOB SUSPD_CONFIG_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(suspd_config STATIC ${SUSPD_CONFIG_SOURCES})
target_include_directories(suspd_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(suspd_config PUBLIC suspd_control suspd_sim suspd_drivers PRIVATE yaml-cpp)
include(GNUInstallDirs)
# Where the shipped scenarios and experiments are (src/shipped_dir.cpp, the only reader). Set on
# that one file, so a new install prefix recompiles it alone.
set_property(SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/src/shipped_dir.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  SUSPD_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}" SUSPD_INSTALLED_CONFIG_DIR="${CMAKE_INSTALL_FULL_DATADIR}/suspd"
  SUSPD_INSTALLED_ETC_DIR="${CMAKE_INSTALL_FULL_SYSCONFDIR}/suspd")
