# gains/: the controller gains in one place.
#  tandem::gains       the gains table (one declaration: units, ranges, max
#                      steps, vehicle-file keys, LCM names) and the request
#                      checks; what tandem-rt links
#  tandem::gains_gate  the gate of a running vehicle: authentication
#                      (libsodium), replay and rate rules; tandem-side and
#                      tandem-gains only, so tandem-rt does not link libsodium
#  tandem::gains_lcm   the LCM request/ack codec
tandem_library(gains
  SOURCES table.cpp request.cpp)
tandem_library(gains_gate
  SOURCES auth.cpp gate.cpp
  DEPS tandem::gains tandem::schema PkgConfig::SODIUM)
tandem_library(gains_lcm
  SOURCES lcm_codec.cpp
  DEPS tandem::gains_gate tandem::msgs)
