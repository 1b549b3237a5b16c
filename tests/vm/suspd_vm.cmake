# suspd_vm_test(NAME name GUEST_COMMAND "cmd args" [FILES f... | src=/guest/dest...]
#               [MODULES ko...] [TIMEOUT s] [HOST_CHECK "cmd args"])
# Registers a CTest test (label "vm") that boots the PREEMPT_RT kernel under qemu with a busybox
# initramfs holding the comedi modules (comedi, comedi_test, plus MODULES) and FILES, runs
# GUEST_COMMAND in it and passes with its exit status. FILES may be generator expressions such
# as $<TARGET_FILE:prog>; a plain FILE lands in /opt/suspd/, on the guest's PATH.
# GUEST_COMMAND is one shell command line without ';' (CMake would split it): a longer guest
# procedure belongs in a script passed in FILES.
# HOST_CHECK, when given, runs on the host after the guest passed, with the serial log's path
# appended; the test then passes with its status (e.g. a comparison with a host-side run).
# Like GUEST_COMMAND it is one command line without ';', split into words at spaces.
# The kernel is downloaded once into SUSPD_VM_CACHE_DIR (below). TIMEOUT (s, default 240)
# bounds the qemu run; the CTest timeout adds 60 s for the download and packing.
set(SUSPD_VM_DIR ${CMAKE_CURRENT_LIST_DIR})
# The downloaded kernel and the system test's Debian root (~300 MB) outlive a build tree, as any
# download cache does, so a fresh clone's test run does not fetch them again.
if(DEFINED ENV{XDG_CACHE_HOME} AND NOT "$ENV{XDG_CACHE_HOME}" STREQUAL "")
  set(suspd_vm_cache_default "$ENV{XDG_CACHE_HOME}/suspd-vm")
elseif(DEFINED ENV{HOME} AND NOT "$ENV{HOME}" STREQUAL "")
  set(suspd_vm_cache_default "$ENV{HOME}/.cache/suspd-vm")
else()
  set(suspd_vm_cache_default "${CMAKE_BINARY_DIR}/vm-cache")
endif()
set(SUSPD_VM_CACHE_DIR "${suspd_vm_cache_default}" CACHE PATH "Where the VM tests keep the kernel and the Debian root")

function(suspd_vm_test)
  cmake_parse_arguments(V "" "NAME;GUEST_COMMAND;TIMEOUT;HOST_CHECK" "FILES;MODULES" ${ARGN})
  if(NOT V_NAME OR NOT V_GUEST_COMMAND)
    message(FATAL_ERROR "suspd_vm_test: NAME and GUEST_COMMAND are required")
  endif()
  # A ';' in GUEST_COMMAND is a CMake list separator: the command would be cut short silently.
  if(V_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "suspd_vm_test(${V_NAME}): unexpected arguments '${V_UNPARSED_ARGUMENTS}' "
      "(no ';' in GUEST_COMMAND: put a longer guest command in a script among FILES)")
  endif()
  if(NOT V_TIMEOUT)
    set(V_TIMEOUT 240)
  endif()
  set(opts)
  foreach(m IN LISTS V_MODULES)
    list(APPEND opts -k ${m})
  endforeach()
  if(V_HOST_CHECK)
    list(APPEND opts -x "${V_HOST_CHECK}")
  endif()
  add_test(NAME ${V_NAME}
    COMMAND ${SUSPD_VM_DIR}/vm_test.sh
      -C ${SUSPD_VM_CACHE_DIR} -w ${CMAKE_CURRENT_BINARY_DIR}/vm-work -n ${V_NAME}
      -t ${V_TIMEOUT} ${opts} -c "${V_GUEST_COMMAND}" ${V_FILES})
  math(EXPR ctest_timeout "${V_TIMEOUT} + 60")
  # One VM at a time: each takes both of the machine's cores under TCG.
  set_tests_properties(${V_NAME} PROPERTIES LABELS vm TIMEOUT ${ctest_timeout} RESOURCE_LOCK suspd_vm)
endfunction()
