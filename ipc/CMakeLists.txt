# ipc/: the shared-memory contract between tandem-rt and tandem-side
# (telemetry ring, timing statistics, status counters, gains mailbox, fault
# bits), versioned as a whole (docs/rt.md).
tandem_library(ipc
  DEPS tandem::rt tandem::gains)
