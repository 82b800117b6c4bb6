# Cross build for an aarch64 onboard PC with Debian's g++-aarch64-linux-gnu.
#
# Preset "aarch64" (TANDEM_PURE_ONLY): only the pure libraries (dynamics,
# control, rt, drivers); their one third-party dependency, Eigen, is
# header-only and architecture independent, so the host's copy is used.
#
# The full program set (scripts/package --arch arm64) needs the arm64 builds
# of LCM, libsodium, urdfdom, TinyXML and MuJoCo. They come from Debian's
# :arm64 packages, in one of two places:
#   TANDEM_AARCH64_SYSROOT=DIR  a root holding them, made by
#       `scripts/setup-deps --arm64` with mmdebstrap --variant=extract
#       (Debian 12's liblcm1 is not Multi-Arch: same, so liblcm-dev:arm64
#       cannot be installed beside the host's liblcm-dev);
#   TANDEM_AARCH64_SYSROOT unset: multiarch, /usr/lib/aarch64-linux-gnu on
#       this host (`apt-get install liblcm-dev:arm64 ...` where that works).
# pkg-config is pointed at the arm64 .pc files only, so nothing of the host's
# amd64 libraries can be picked up.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
# Header-only, arch-independent packages (Eigen) are found on the host.
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
# Passed on to try_compile projects, which re-read this file.
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES TANDEM_AARCH64_SYSROOT)

if(TANDEM_AARCH64_SYSROOT)
  if(NOT EXISTS "${TANDEM_AARCH64_SYSROOT}/usr/lib/aarch64-linux-gnu")
    message(FATAL_ERROR "TANDEM_AARCH64_SYSROOT=${TANDEM_AARCH64_SYSROOT}: no usr/lib/aarch64-linux-gnu "
                        "in it (make it with scripts/setup-deps --arm64)")
  endif()
  set(CMAKE_SYSROOT "${TANDEM_AARCH64_SYSROOT}")
  set(CMAKE_FIND_ROOT_PATH "${TANDEM_AARCH64_SYSROOT}")
  list(APPEND CMAKE_PREFIX_PATH /usr/share/eigen3/cmake)
  set(ENV{PKG_CONFIG_SYSROOT_DIR} "${TANDEM_AARCH64_SYSROOT}")
  set(ENV{PKG_CONFIG_LIBDIR}
      "${TANDEM_AARCH64_SYSROOT}/usr/lib/aarch64-linux-gnu/pkgconfig:${TANDEM_AARCH64_SYSROOT}/usr/share/pkgconfig")
else()
  set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu /)
  list(APPEND CMAKE_PREFIX_PATH /usr/share/eigen3/cmake)
  set(ENV{PKG_CONFIG_LIBDIR} "/usr/lib/aarch64-linux-gnu/pkgconfig:/usr/share/pkgconfig")
endif()
