# host/: what tandem-host-check judges (docs/host-check.md): the host's facts
# read from a root directory (the live system or a captured tree), pure
# verdicts on them, the run-time fixes, cyclictest, the report. Depends on
# error/ only (and nlohmann_json for cyclictest's output and the report).
tandem_library(host
  SOURCES host_facts.cpp verdicts.cpp host_fix.cpp cyclictest.cpp report.cpp
  DEPS tandem::error nlohmann_json::nlohmann_json)
