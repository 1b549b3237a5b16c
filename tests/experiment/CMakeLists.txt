# tests/experiment: the road servo's command path (shaper, supervisor, tick), the experiment
# sequencer, and whole experiments on the simulated bench (suspd experiment).
suspd_test(test_road_shaper SOURCES test_road_shaper.cpp LIBS suspd_realtime LABELS unit)
suspd_test(test_experiment_sim SOURCES test_experiment_sim.cpp LIBS suspd_offline LABELS unit)
suspd_test(test_experiment_report SOURCES test_experiment_report.cpp LIBS suspd_offline LABELS unit)
suspd_test(test_experiment_no_alloc SOURCES test_experiment_no_alloc.cpp LIBS suspd_offline LABELS unit)
