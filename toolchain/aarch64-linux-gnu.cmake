# Cross build for an aarch64 onboard PC with Debian's g++-aarch64-linux-gnu.
# Only the pure libraries (dynamics, control, rt, drivers) are built this way
# (preset "aarch64" sets TANDEM_PURE_ONLY); their one third-party dependency,
# Eigen, is header-only and architecture independent, so the host's copy is
# used for it.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
# Header-only, arch-independent packages (Eigen) are found on the host.
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
list(APPEND CMAKE_PREFIX_PATH /usr/share/eigen3/cmake)
