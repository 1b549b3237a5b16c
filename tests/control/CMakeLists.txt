# control/ unit tests: one source file per component, one binary.
suspd_test(suspd_control_tests
  SOURCES
    test_iso2631.cpp
    test_ndob.cpp
    test_switching.cpp
    test_smc_ndob.cpp
    test_smc.cpp
    test_passive.cpp
    test_gains.cpp
    test_gain_table.cpp
    test_estimator.cpp
    test_metrics.cpp
    test_no_alloc.cpp
    test_weighting.cpp
  LIBS suspd_control
  LABELS unit control)

# The regulator-lag extension (docs/valve-lag.md): the unit tests compare the valve estimate
# with the simulated bench's regulator; the closed-loop ones run the bench's pipeline.
suspd_test(suspd_control_valve_lag_tests
  SOURCES test_valve_lag.cpp
  LIBS suspd_control suspd_sim
  LABELS unit control)
suspd_test(suspd_control_valve_lag_closed_loop_tests
  SOURCES test_valve_lag_closed_loop.cpp
  LIBS suspd_offline
  LABELS control closed_loop)
