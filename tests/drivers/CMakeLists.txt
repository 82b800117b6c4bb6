tandem_gtest(drivers_test
  SOURCES frame_test.cpp bit_timing_test.cpp sim_bus_test.cpp sim_fault_test.cpp
    canopen_test.cpp cia402_test.cpp drive_test.cpp ft_codec_test.cpp bus_layout_test.cpp
    socket_can_test.cpp candump_test.cpp bus_open_test.cpp qdd_drive_test.cpp frame_names_test.cpp
  LIBS tandem::drivers)
# The quasi-direct-drive protocols' codecs (issue 19), one binary each.
tandem_gtest(mit_codec_test SOURCES mit_codec_test.cpp LIBS tandem::drivers)
tandem_gtest(moteus_codec_test SOURCES moteus_codec_test.cpp LIBS tandem::drivers)
tandem_gtest(odrive_codec_test SOURCES odrive_codec_test.cpp LIBS tandem::drivers)
# rt_guard interposes malloc and pthread locks for the whole executable: its own binary.
tandem_gtest(drivers_alloc_test SOURCES can_cycle_alloc_test.cpp LIBS tandem::drivers tandem::rt_guard)
# Threads sharing one SimBus; also built and run by the tsan preset.
tandem_gtest(drivers_threads_test SOURCES sim_bus_threads_test.cpp LIBS tandem::drivers LABELS unit tsan TIMEOUT 120)
