suspd_test(test_config
  SOURCES
    test_config_errors.cpp
    test_scenarios.cpp
    test_gains_schema.cpp
    test_extends.cpp
    test_loader_robustness.cpp
    test_sim_bench.cpp
    test_key_origin.cpp
    test_metrics_weighting.cpp
    test_plant_file.cpp
    test_experiment.cpp
    test_road_servo_config.cpp
  LIBS suspd_config
  LABELS unit)
