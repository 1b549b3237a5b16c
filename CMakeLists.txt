cmake_minimum_required(VERSION 3.25)
project(suspd VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()
# A system daemon: the unit runs /usr/bin/suspd with /etc/suspd/bench.yaml, and GNUInstallDirs
# puts the configuration in /etc only for the /usr prefix, so install into /usr unless told
# otherwise; the Debian package needs exactly that (systemd/CMakeLists.txt checks it).
if(CMAKE_INSTALL_PREFIX_INITIALIZED_TO_DEFAULT)
  set(CMAKE_INSTALL_PREFIX /usr CACHE PATH "Install prefix" FORCE)
endif()

option(SUSPD_WERROR "Treat warnings as errors (on in CI)" OFF)
option(SUSPD_BUILD_TESTS "Build the tests" ON)
option(SUSPD_BUILD_BENCH "Build the benchmarks" ON)
option(SUSPD_SANITIZE "Sanitizer to build with: address, thread, or empty" "")

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
# Every symbol bound at load time (-z now, with RELRO): the real-time loop never takes a lazy
# PLT resolution on a first call, and the GOT is read-only after start-up (lintian's bindnow).
add_link_options(-Wl,-z,relro -Wl,-z,now)
if(SUSPD_WERROR)
  add_compile_options(-Werror)
endif()
if(SUSPD_SANITIZE)
  add_compile_options(-fsanitize=${SUSPD_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${SUSPD_SANITIZE})
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(COMEDI REQUIRED IMPORTED_TARGET comedilib)
# MATLAB .mat export of recordings (`suspd export --mat`).
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
# The recording's block CRC (zlib's crc32).
find_package(ZLIB REQUIRED)
# Derivative-free, constrained optimisation for `suspd identify` and `suspd tune`.
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt_cxx)
find_package(Threads REQUIRED)

# Dependencies point one way: daemon -> drivers, sim, control, config.
add_subdirectory(control)
add_subdirectory(sim)
add_subdirectory(drivers)
add_subdirectory(config)
add_subdirectory(daemon)

if(SUSPD_BUILD_TESTS)
  enable_testing()
  find_package(Catch2 2 REQUIRED)
  include(Catch)
  add_subdirectory(tests)
endif()
if(SUSPD_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

# Installation on the bench PC (cmake --install build) and the Debian package built from the same
# rules (cmake --build build --target package): systemd/CMakeLists.txt.
add_subdirectory(systemd)
