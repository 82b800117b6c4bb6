# side/: the vehicle's non-real-time side over LCM: channel names, the link
# to tandem-rt's shared memory, and SideCore (telemetry publishing, gains
# validation and acks, team task requests: TeamGate). tandem-side,
# tandem-gains and tandem-team link it; tandem-rt not.
tandem_library(side
  SOURCES channels.cpp side_core.cpp shm_rt_link.cpp team_gate.cpp
  DEPS tandem::gains_lcm tandem::ipc tandem::rt tandem::msgs tandem::team)
