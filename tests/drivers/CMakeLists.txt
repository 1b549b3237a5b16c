# drivers/ tests: units, the channel map, the valve and road stages; the Comedi backend and the safe
# write against a fake 6229 (the road servo included); the sim backend.
suspd_test(drivers_units_test
  SOURCES test_units.cpp test_channel_map.cpp test_valve_stage.cpp test_road_stage.cpp
  LIBS suspd_drivers
  LABELS unit)

suspd_test(drivers_comedi_test
  SOURCES test_comedi_open.cpp test_comedi_tick.cpp test_comedi_servo.cpp test_comedi_lock.cpp test_safe_write.cpp fake_comedi.cpp
  LIBS suspd_drivers
  LABELS unit)

suspd_test(drivers_sim_test
  SOURCES test_sim_daq.cpp test_sim_faults.cpp test_sim_servo.cpp
  LIBS suspd_drivers suspd_sim
  LABELS unit)
