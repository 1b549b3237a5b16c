# drivers/ tests: units and the channel map; the Comedi backend against a fake 6229; the sim backend.
suspd_test(drivers_units_test
  SOURCES test_units.cpp test_channel_map.cpp
  LIBS suspd_drivers
  LABELS unit)

suspd_test(drivers_comedi_test
  SOURCES test_comedi_open.cpp test_comedi_tick.cpp fake_comedi.cpp
  LIBS suspd_drivers
  LABELS unit)

suspd_test(drivers_sim_test
  SOURCES test_sim_daq.cpp test_sim_faults.cpp
  LIBS suspd_drivers suspd_sim
  LABELS unit)
