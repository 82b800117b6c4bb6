# error/: the one error hierarchy (class Error and its kinds); header only,
# every library may use it.
tandem_library(error)
