# tests/web_e2e/: the page in headless Chromium (Debian's, driven by playwright-core from the
# npm packages) against `suspd web` in front of `suspd run --backend sim`; run_e2e.sh then
# finds the page's lambda change in the recording. Skipped (77) without chromium or the npm
# packages. SUSPD_WEB_SCREENSHOT=docs/web.png in the environment refreshes the README's picture.
if(TARGET suspd)
  add_test(NAME web_e2e
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_e2e.sh $<TARGET_FILE:suspd> ${PROJECT_SOURCE_DIR})
  # RESOURCE_LOCK: a browser and two processes; sharing two cores with another process test
  # only makes the loop late and the test slow.
  set_tests_properties(web_e2e PROPERTIES LABELS "web;e2e" TIMEOUT 180 SKIP_RETURN_CODE 77
    RESOURCE_LOCK suspd_browser)
endif()
