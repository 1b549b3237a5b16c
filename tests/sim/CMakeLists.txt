# Unit tests of sim/: air spring, RK4, plant, roads, sensors, the road servo, and the no-allocation proof.
suspd_test(sim_air_spring_test SOURCES air_spring_test.cpp LIBS suspd_sim LABELS unit)
suspd_test(sim_rk4_test SOURCES rk4_test.cpp LIBS suspd_sim LABELS unit)
suspd_test(sim_plant_test SOURCES plant_test.cpp LIBS suspd_sim LABELS unit)
suspd_test(sim_road_test SOURCES road_test.cpp LIBS suspd_sim LABELS unit)
suspd_test(sim_sensors_test SOURCES sensors_test.cpp LIBS suspd_sim LABELS unit)
suspd_test(sim_no_alloc_test SOURCES no_alloc_test.cpp LIBS suspd_sim LABELS unit)
suspd_test(sim_road_sines_test SOURCES road_sines_test.cpp LIBS suspd_sim LABELS unit)
suspd_test(sim_servo_test SOURCES servo_test.cpp LIBS suspd_sim LABELS unit)
