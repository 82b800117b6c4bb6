# schema/: the configuration-file machinery shared by every loader: the
# field-table schema (types, units, ranges, file:line errors), number and
# list parsing, and ConfigError. TOML is read here, nothing robot-specific.
tandem_library(schema
  SOURCES parse.cpp config_error.cpp schema.cpp
  DEPS tandem::error tomlplusplus::tomlplusplus)
