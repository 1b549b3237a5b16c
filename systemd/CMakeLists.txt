# Installation on the bench PC and the Debian package: one set of install rules serves both
# `cmake --install build` and `cmake --build build --target package` (CPack, DEB).
include(GNUInstallDirs)

# Where systemd and udev look. With the /usr prefix these are bookworm's own places: debhelper,
# systemd.pc and udev.pc there say /lib/systemd/system and /lib/udev/rules.d, and bookworm's
# lintian marks moving them to /usr/lib as uncoordinated (tag unmerged-usr); sysusers.d and
# tmpfiles.d are /usr/lib already. Any other prefix keeps them under it, as systemd and udev
# also read /usr/local/lib/... .
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(SUSPD_UNITDIR /lib/systemd/system)
  set(SUSPD_UDEVRULESDIR /lib/udev/rules.d)
else()
  set(SUSPD_UNITDIR lib/systemd/system)
  set(SUSPD_UDEVRULESDIR lib/udev/rules.d)
endif()
set(SUSPD_ETCDIR ${CMAKE_INSTALL_FULL_SYSCONFDIR}/suspd)
set(top ${PROJECT_SOURCE_DIR})

install(TARGETS suspd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TARGET suspctl)
  install(TARGETS suspctl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# Configuration users edit: every file installed here is a dpkg conffile (see conffiles below),
# so the list is the same glob for both.
file(GLOB SUSPD_GAIN_FILES CONFIGURE_DEPENDS ${top}/config/gains/*.yaml)
install(FILES ${top}/config/bench.yaml ${top}/config/sim.yaml DESTINATION ${SUSPD_ETCDIR})
install(FILES ${SUSPD_GAIN_FILES} DESTINATION ${SUSPD_ETCDIR}/gains)
install(DIRECTORY ${top}/config/scenarios DESTINATION ${CMAKE_INSTALL_DATADIR}/suspd)
install(DIRECTORY ${top}/config/experiments DESTINATION ${CMAKE_INSTALL_DATADIR}/suspd)
# `suspd report --png` runs it with python3 (matplotlib), from share/suspd beside the binary.
install(FILES ${top}/sim/report_figure.py DESTINATION ${CMAKE_INSTALL_DATADIR}/suspd)

install(FILES suspd.service DESTINATION ${SUSPD_UNITDIR})
# `suspd web`, the browser page: installed, not enabled (systemctl enable --now suspd-web).
install(FILES suspd-web.service DESTINATION ${SUSPD_UNITDIR})
install(FILES device-timeout.conf DESTINATION ${SUSPD_UNITDIR}/dev-comedi0.device.d RENAME suspd.conf)
install(FILES suspd.sysusers DESTINATION lib/sysusers.d RENAME suspd.conf)
install(FILES suspd.tmpfiles DESTINATION lib/tmpfiles.d RENAME suspd.conf)
install(FILES 90-suspd-comedi.rules DESTINATION ${SUSPD_UDEVRULESDIR})

# Documentation: the unit's Documentation= is the README (with the figure it links); Debian's
# copyright and changelog (gzip -9n: no name or time stamp, so the package is reproducible).
find_program(SUSPD_GZIP gzip REQUIRED)
set(changelog_gz ${CMAKE_CURRENT_BINARY_DIR}/changelog.Debian.gz)
add_custom_command(OUTPUT ${changelog_gz}
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/debian/changelog
          ${CMAKE_CURRENT_BINARY_DIR}/changelog.Debian
  COMMAND ${SUSPD_GZIP} -9nf ${CMAKE_CURRENT_BINARY_DIR}/changelog.Debian
  DEPENDS debian/changelog VERBATIM)
add_custom_target(suspd_deb_changelog ALL DEPENDS ${changelog_gz})
install(FILES ${top}/README.md debian/copyright ${changelog_gz} DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES ${top}/docs/paper-bump.png DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs)
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples FILES_MATCHING PATTERN "*.conf")

# bench/latency.sh as it is: it cds to its own parent and runs build/daemon/suspd with
# config/sim.yaml (which extends bench.yaml, which names gains/paper.yaml). lib/suspd mirrors that
# layout, with the pristine configs (not /etc's, so a measurement does not depend on local
# edits) and build/daemon/suspd a relative link to the installed binary: run it as
# /usr/lib/suspd/bench/latency.sh [SECONDS].
set(latency_dir lib/suspd)
file(RELATIVE_PATH suspd_link_target ${CMAKE_INSTALL_PREFIX}/${latency_dir}/build/daemon
     ${CMAKE_INSTALL_FULL_BINDIR}/suspd)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/latency)
file(CREATE_LINK ${suspd_link_target} ${CMAKE_CURRENT_BINARY_DIR}/latency/suspd SYMBOLIC)
install(PROGRAMS ${top}/bench/latency.sh DESTINATION ${latency_dir}/bench)
install(FILES ${top}/config/sim.yaml ${top}/config/bench.yaml DESTINATION ${latency_dir}/config)
install(FILES ${SUSPD_GAIN_FILES} DESTINATION ${latency_dir}/config/gains)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/latency/suspd DESTINATION ${latency_dir}/build/daemon)

# ---- The Debian package -------------------------------------------------------------------
# conffiles: CPack marks nothing under /etc by itself.
set(conffiles "${SUSPD_ETCDIR}/bench.yaml\n${SUSPD_ETCDIR}/sim.yaml\n")
foreach(f IN LISTS SUSPD_GAIN_FILES)
  get_filename_component(n ${f} NAME)
  string(APPEND conffiles "${SUSPD_ETCDIR}/gains/${n}\n")
endforeach()
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/conffiles CONTENT "${conffiles}" @ONLY)

set(SUSPD_PACKAGE_MAINTAINER "suspd maintainers <suspd@example.org>" CACHE STRING
    "Maintainer: field of the Debian package (the lab's address)")

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME suspd)
set(CPACK_PACKAGE_VENDOR "the suspd authors")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "${SUSPD_PACKAGE_MAINTAINER}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "real-time controller for a pneumatic active-suspension bench")
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION [=[
suspd is the hard-real-time controller daemon of a pneumatic active-suspension
quarter-car test bench on an NI PCI-6229 card (Comedi). A fixed-rate loop reads
the sensors, estimates the chassis state, runs a nonlinear disturbance
observer with a sliding-mode controller and writes the valve voltage; the valve
is put back to its safe voltage on every exit and fault path.

The package holds the daemon (suspd run), the simulated bench (suspd sim), the
control-socket client suspctl, a live scope and gain panel for a browser
(suspd web), hardened systemd units, and the sysusers, tmpfiles and udev
snippets that let the unprivileged suspd user drive the card. The services are
not enabled on installation.]=])
set(CPACK_PACKAGING_INSTALL_PREFIX ${CMAKE_INSTALL_PREFIX})
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_RELEASE 1)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${SUSPD_PACKAGE_MAINTAINER}")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# The libraries come from dpkg-shlibdeps (libcomedi0, libyaml-cpp, libspdlog, libfmt, ...).
# systemd: postinst needs systemd-sysusers and systemd-tmpfiles, and the unit is the product.
# udev: without it the comedi nodes stay root-only and untagged, so the unprivileged service
# could neither open the card nor be ordered after dev-comedi0.device.
# procps: the unit's ExecReload=/bin/kill (SIGHUP reloads the gains); not in a minimal system.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "systemd, udev, procps")
# For /usr/lib/suspd/bench/latency.sh: cyclictest and the summary's python3; for
# `suspd report --png`: matplotlib (the figure's script).
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "rt-tests, python3, python3-matplotlib")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
  ${CMAKE_CURRENT_SOURCE_DIR}/debian/postinst
  ${CMAKE_CURRENT_SOURCE_DIR}/debian/prerm
  ${CMAKE_CURRENT_SOURCE_DIR}/debian/postrm
  ${CMAKE_CURRENT_BINARY_DIR}/conffiles)
# Scripts 0755, conffiles 0644, whatever the checkout's modes.
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION TRUE)
# The package's paths assume /usr (the configuration in /etc/suspd, where the unit reads it):
# refuse to build it from a tree configured for another prefix instead of shipping a broken one.
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/cpack_project_config.cmake CONTENT [=[
if(CPACK_GENERATOR STREQUAL "DEB" AND NOT "@CMAKE_INSTALL_PREFIX@" STREQUAL "/usr")
  message(FATAL_ERROR "suspd: the Debian package needs a build tree configured with "
    "CMAKE_INSTALL_PREFIX=/usr (this one has @CMAKE_INSTALL_PREFIX@): "
    "cmake -S . -B build -DCMAKE_INSTALL_PREFIX=/usr")
endif()
]=] @ONLY)
set(CPACK_PROJECT_CONFIG_FILE ${CMAKE_CURRENT_BINARY_DIR}/cpack_project_config.cmake)
set(CPACK_SOURCE_GENERATOR TGZ)
set(CPACK_SOURCE_IGNORE_FILES "/\\\\.git/" "/build[^/]*/" "/out/")
include(CPack)
