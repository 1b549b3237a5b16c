# tests/vm/: real Linux Comedi (the comedi_test driver) under a PREEMPT_RT kernel in qemu.
# The scripts (fetch_kernel.sh, make_initramfs.sh, init.sh, run_vm.sh, vm_test.sh) are reusable:
# suspd_vm_test() below takes the guest command line and the files to include.
option(SUSPD_VM_TESTS "Register the VM tests (qemu + Debian's PREEMPT_RT kernel + comedi_test)" ON)
option(SUSPD_VM_BENCH_EMULATOR "Build the bench emulator (needs suspd_sim and suspd_control)" ON)
include(${CMAKE_CURRENT_SOURCE_DIR}/suspd_vm.cmake)

# Smoke test of the kernel's comedi_test loopback through comedilib (no suspd code).
add_executable(comedi_loopback_check comedi_loopback_check.cpp)
target_link_libraries(comedi_loopback_check PRIVATE PkgConfig::COMEDI)

if(SUSPD_VM_TESTS)
  # About 10 s under TCG once the kernel is cached, about 20 s with the ~70 MB download.
  suspd_vm_test(NAME vm_comedi_loopback TIMEOUT 180
    GUEST_COMMAND "comedi_loopback_check --fresh"
    FILES $<TARGET_FILE:comedi_loopback_check>)
endif()

# The road servo's AO channel (issue 12) through suspd's own ComediDaq: valve on AO 0, servo on
# AO 1, each write_outputs() read back through comedi_test's loopback. About 10 s under TCG
# (the boot; the check itself takes milliseconds).
if(TARGET suspd_drivers)
  add_executable(road_servo_check road_servo_check.cpp)
  target_link_libraries(road_servo_check PRIVATE suspd_drivers PkgConfig::COMEDI)
  if(SUSPD_VM_TESTS)
    suspd_vm_test(NAME vm_road_servo TIMEOUT 180
      GUEST_COMMAND "road_servo_check"
      FILES $<TARGET_FILE:road_servo_check>)
  endif()
endif()

# The bench emulator for the closed-loop VM test. It needs the sim plant and roads and the
# control metrics, which teammates may still be writing: build it only once their
# implementations exist, so the smoke test never depends on them.
function(suspd_vm_room_defines out room regex)
  file(GLOB srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${room}/src/*.cpp)
  set(found FALSE)
  foreach(f IN LISTS srcs)
    file(STRINGS ${f} hit REGEX "${regex}" LIMIT_COUNT 1)
    if(hit)
      set(found TRUE)
      break()
    endif()
  endforeach()
  set(${out} ${found} PARENT_SCOPE)
endfunction()

if(SUSPD_VM_BENCH_EMULATOR AND TARGET suspd_sim AND TARGET suspd_control)
  suspd_vm_room_defines(have_plant sim "Plant::step")
  suspd_vm_room_defines(have_road sim "make_bump_road")
  suspd_vm_room_defines(have_metrics control "MetricsAccumulator::add")
  if(have_plant AND have_road AND have_metrics)
    add_executable(bench_emulator bench_emulator.cpp bench_io.cpp lockstep.cpp)
    target_link_libraries(bench_emulator PRIVATE suspd_sim suspd_control PkgConfig::COMEDI
      CLI11::CLI11 nlohmann_json::nlohmann_json)
    if(SUSPD_VM_TESTS)
      # The emulator alone, valve held at u0 = 5 V (passive), 3 s of the sine road at 500 Hz;
      # emulator_passive_sine.sh runs it in the guest and holds the expected values.
      suspd_vm_test(NAME vm_bench_emulator TIMEOUT 180
        GUEST_COMMAND "emulator_passive_sine.sh"
        FILES $<TARGET_FILE:bench_emulator> ${CMAKE_CURRENT_SOURCE_DIR}/emulator_passive_sine.sh)
      # The closed loop through the kernel: `suspd run --backend comedi` (config/vm-comedi-test.yaml)
      # against the emulator for 8 s of the bump at 200 Hz (closed_loop_guest.sh), then, on the
      # host, the metrics against `suspd sim` on vm-paper-bump.yaml (closed_loop_check.py).
      # suspd finds its config through SUSPD_CONFIG_DIR, an absolute path into this source
      # tree: config/ goes into the guest at that same path. About 30 s under TCG.
      find_package(Python3 COMPONENTS Interpreter)
      if(TARGET suspd AND Python3_Interpreter_FOUND)
        suspd_vm_test(NAME vm_closed_loop TIMEOUT 200
          GUEST_COMMAND "closed_loop_guest.sh ${PROJECT_SOURCE_DIR}/config/vm-comedi-test.yaml 8"
          FILES $<TARGET_FILE:bench_emulator> $<TARGET_FILE:suspd> ${CMAKE_CURRENT_SOURCE_DIR}/closed_loop_guest.sh
                ${PROJECT_SOURCE_DIR}/config=${PROJECT_SOURCE_DIR}/config
          HOST_CHECK "${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/closed_loop_check.py --suspd $<TARGET_FILE:suspd> --scenario ${CMAKE_CURRENT_SOURCE_DIR}/vm-paper-bump.yaml")
      else()
        message(STATUS "tests/vm: vm_closed_loop skipped (no suspd target or no python3)")
      endif()
    endif()
    # The system test: the Debian package (tests/package's package_deb) under systemd as PID 1
    # in the VM, on a cached Debian root (systest.sh, systest_guest.sh). About 2 minutes under
    # TCG once the root is cached, plus about a minute the first time (debootstrap).
    if(SUSPD_VM_TESTS AND TARGET suspd)
      add_executable(recording_check recording_check.cpp)
      target_link_libraries(recording_check PRIVATE suspd_recording nlohmann_json::nlohmann_json)
      add_test(NAME vm_systemd
        COMMAND ${SUSPD_VM_DIR}/systest.sh -C ${SUSPD_VM_CACHE_DIR}
          -w ${CMAKE_CURRENT_BINARY_DIR}/vm-work/systemd -d ${CMAKE_BINARY_DIR}/package/suspd.deb -t 360
          $<TARGET_FILE:bench_emulator> $<TARGET_FILE:recording_check>)
      # RUN_SERIAL: the guest's watchdog is 2 s of wall time; with a second test competing for the
      # two cores the emulated guest stalls more, and a stall is a spurious watchdog kill.
      set_tests_properties(vm_systemd PROPERTIES LABELS vm TIMEOUT 540 RESOURCE_LOCK suspd_vm
        FIXTURES_REQUIRED suspd_deb RUN_SERIAL TRUE)
    endif()
  else()
    message(STATUS "tests/vm: bench_emulator skipped (sim Plant/roads or control metrics not implemented yet)")
  endif()
endif()
