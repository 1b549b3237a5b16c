suspd_test(test_tune SOURCES test_tune.cpp LIBS suspd_tuning LABELS tune)

# The command line's refusals: exit 2 with a message naming what is wrong.
function(tune_cli_refuses name regex)
  string(REPLACE ";" "|" _args "${ARGN}")
  add_test(NAME tune_cli_${name}
    COMMAND ${CMAKE_COMMAND} "-DCMD=$<TARGET_FILE:suspd>|tune|${_args}" -DEXPECT_RC=2 "-DREGEX=${regex}"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
  set_tests_properties(tune_cli_${name} PROPERTIES LABELS tune)
endfunction()
tune_cli_refuses(unknown_scenario "unknown scenario 'nope'" --scenario nope)
tune_cli_refuses(unknown_param "'gamma' is not a numeric gain; tunable: lambda" --scenario paper-bump --params lambda,gamma)
tune_cli_refuses(unknown_metric "unknown metric 'comfort'" --scenario paper-bump --objective comfort)
tune_cli_refuses(bad_constraint "expected METRIC<VALUE" --scenario paper-bump --constraint peak_rsd=0.8)
tune_cli_refuses(bound_outside "outside the gain table's" --scenario paper-bump --bounds lambda=0:1000)
tune_cli_refuses(bad_mass "positive mass in kg" --scenario paper-bump --mass 30,heavy)
tune_cli_refuses(no_scenario "--scenario is required" --budget 3)
