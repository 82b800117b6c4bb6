# drivers/: CAN buses, drive and sensor codecs. Depends on rt only.
tandem_library(drivers
  SOURCES can/frame.cpp
  DEPS tandem::rt)
