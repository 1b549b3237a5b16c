# tests/package/: the Debian package (systemd/CMakeLists.txt), built by CPack from this tree.
# package_deb leaves it at the fixed path package/suspd.deb (fixture suspd_deb), which the
# other tests here and the VM system test use. Nothing here touches the host's system: the
# package is only extracted into temporary directories.
set(suspd_pkg_dir ${CMAKE_BINARY_DIR}/package)
set(suspd_deb ${suspd_pkg_dir}/suspd.deb)

add_test(NAME package_deb
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/build_deb.sh ${CMAKE_CPACK_COMMAND}
          ${CMAKE_BINARY_DIR}/CPackConfig.cmake ${suspd_pkg_dir})
set_tests_properties(package_deb PROPERTIES FIXTURES_SETUP suspd_deb LABELS package TIMEOUT 300)

add_test(NAME package_contents
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_contents.sh ${suspd_deb} ${PROJECT_SOURCE_DIR}
          ${PROJECT_VERSION})
add_test(NAME package_lintian COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_lintian.sh ${suspd_deb})
add_test(NAME package_unit_verify
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_unit_verify.sh ${suspd_deb})
add_test(NAME package_latency_script
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_latency.sh ${suspd_deb})
set_tests_properties(package_contents package_lintian package_unit_verify package_latency_script
  PROPERTIES FIXTURES_REQUIRED suspd_deb LABELS package TIMEOUT 300)
set_tests_properties(package_latency_script PROPERTIES SKIP_RETURN_CODE 77)
