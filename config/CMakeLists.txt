# config/: the YAML files users edit, and the loader with its schema (file:line errors).
file(GLOB SUSPD_CONFIG_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(suspd_config STATIC ${SUSPD_CONFIG_SOURCES})
target_include_directories(suspd_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(suspd_config PUBLIC suspd_control suspd_sim suspd_drivers PRIVATE yaml-cpp)
include(GNUInstallDirs)
# PRIVATE: only scenario.cpp reads them, so a new install prefix recompiles one file.
target_compile_definitions(suspd_config PRIVATE SUSPD_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  SUSPD_INSTALLED_CONFIG_DIR="${CMAKE_INSTALL_FULL_DATADIR}/suspd")
