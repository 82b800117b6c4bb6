# Toolchain of the fuzz preset: x86-64 Linux like toolchain/x86_64-linux-gnu.cmake,
# but without fixing the compilers to GCC, so that the preset's cache variables
# (CMAKE_C_COMPILER / CMAKE_CXX_COMPILER = Debian's clang-14) choose them:
# libFuzzer (-fsanitize=fuzzer) exists only in clang.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR x86_64)
