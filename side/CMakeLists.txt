# side/: the vehicle's non-real-time side over LCM: channel names, the link
# to tandem-rt's shared memory, and SideCore (telemetry publishing, gains
# validation and acks). tandem-side and tandem-gains link it; tandem-rt not.
tandem_library(side
  SOURCES channels.cpp side_core.cpp shm_rt_link.cpp
  DEPS tandem::gains_lcm tandem::ipc tandem::rt tandem::msgs)
