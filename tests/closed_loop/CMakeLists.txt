suspd_test(test_closed_loop SOURCES test_paper_results.cpp test_determinism.cpp test_no_alloc_tick.cpp
           test_golden_metrics.cpp
           LIBS suspd_offline LABELS closed_loop)

# The command line as users meet it: exit codes and messages of `suspd sim`.
set(SUSPD $<TARGET_FILE:suspd>)
function(suspd_cli_test name regex)
  add_test(NAME cli/${name} COMMAND ${ARGN})
  set_tests_properties(cli/${name} PROPERTIES PASS_REGULAR_EXPRESSION "${regex}" LABELS cli)
endfunction()
set(DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
suspd_cli_test(sim_table "rms_acc_w.*\n.*peak_x1" ${SUSPD} sim --scenario paper-sin --controller passive,smc-ndob)
suspd_cli_test(sim_json "\"controllers\":\\{\"passive\":\\{\"peak_acc\"" ${SUSPD} sim --scenario paper-sin --controller passive --json)
# Bad input exits 2 with one clear message; the wrapper checks both.
set(EXPECT2 ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.sh)
suspd_cli_test(unknown_scenario "exit=2 .*unknown scenario 'nope'; known: .*paper-bump" ${EXPECT2} ${SUSPD} sim --scenario nope)
suspd_cli_test(unknown_key "exit=2 .*\\(--set\\) gains.lamda: unknown key \\(did you mean 'lambda'\\?\\)"
               ${EXPECT2} ${SUSPD} sim --set gains.lamda=3)
suspd_cli_test(bad_range "exit=2 .*gains.lambda: -2 is out of range; allowed \\(0, 200\\] 1/s" ${EXPECT2} ${SUSPD} sim --set gains.lambda=-2)
suspd_cli_test(unknown_controller "exit=2 .*'pid' is not a controller; allowed: passive, smc, smc-ndob"
               ${EXPECT2} ${SUSPD} sim --controller passive,pid)
suspd_cli_test(bad_csv "exit=2 .*bad-road.csv:4: " ${EXPECT2} ${SUSPD} sim --road-csv ${DATA}/bad-road.csv)
suspd_cli_test(csv_road "exit=0 .*scenario paper-bump" ${EXPECT2} ${SUSPD} sim --controller passive --road-csv ${DATA}/step-road.csv)
suspd_cli_test(bad_gains_file "exit=2 .*bad-gains.yaml:3:[0-9]+: gains.eta: 0 is out of range"
               ${EXPECT2} ${SUSPD} sim --gains ${DATA}/bad-gains.yaml)
# A plant that blows up (RK4 far beyond its stability limit) says when and which state; exit 3.
suspd_cli_test(plant_nonfinite "exit=3 .*the plant went non-finite at t = [0-9.]+ s \\(state x[1-4]\\)"
               ${EXPECT2} ${SUSPD} sim --controller passive --set sim.plant_rate=200 --set control.rate=200 --set plant.kt=1e9)
