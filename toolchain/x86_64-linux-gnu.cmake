# Native x86-64 Linux build with Debian's GCC (the default toolchain of the
# release/debug/tsan presets). Baseline x86-64: -march=native is a separate
# option (TANDEM_NATIVE) because the onboard PC is not the build machine.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR x86_64)
set(CMAKE_C_COMPILER gcc)
set(CMAKE_CXX_COMPILER g++)
