# rt/: the real-time executive. Depends on libc/pthread only (DESIGN.md).
tandem_library(rt
  SOURCES timespec.cpp
  DEPS Threads::Threads)
