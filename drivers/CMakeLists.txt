# drivers/: CAN buses, drive and sensor codecs. Depends on rt only.
tandem_library(drivers
  SOURCES
    can/frame.cpp can/can_bus.cpp can/bit_timing.cpp can/sim_bus.cpp
  DEPS tandem::rt)
# shm_open lives in librt on older glibc; harmless on newer ones.
target_link_libraries(tandem_drivers PUBLIC rt)
