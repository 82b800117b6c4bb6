# Compiler flags shared by every tandem target (applied through tandem::flags).
add_library(tandem_flags INTERFACE)
add_library(tandem::flags ALIAS tandem_flags)

target_compile_options(tandem_flags INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion
  -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual
  -Wnull-dereference -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
if(TANDEM_WERROR)
  target_compile_options(tandem_flags INTERFACE -Werror)
endif()

if(TANDEM_NATIVE)
  # Eigen aligns fixed-size types to 32 bytes under AVX; oracle glue (KDL,
  # MuJoCo, built for baseline x86-64) must not receive Eigen objects from such
  # code. See docs/performance.md.
  target_compile_options(tandem_flags INTERFACE -march=native)
endif()

if(TANDEM_SANITIZE AND TANDEM_TSAN)
  message(FATAL_ERROR "TANDEM_SANITIZE and TANDEM_TSAN cannot be combined")
endif()
if(TANDEM_SANITIZE)
  target_compile_options(tandem_flags INTERFACE
    -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(tandem_flags INTERFACE -fsanitize=address,undefined)
endif()
if(TANDEM_TSAN)
  target_compile_options(tandem_flags INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(tandem_flags INTERFACE -fsanitize=thread)
endif()

# Headers are included as "<folder>/<file>.hpp" from the project root.
target_include_directories(tandem_flags INTERFACE ${PROJECT_SOURCE_DIR})

# tandem_library(NAME folder SOURCES ... DEPS ...): one library per folder.
function(tandem_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  if(ARG_SOURCES)
    add_library(tandem_${name} STATIC ${ARG_SOURCES})
    target_link_libraries(tandem_${name} PUBLIC tandem::flags ${ARG_DEPS})
  else()
    add_library(tandem_${name} INTERFACE)
    target_link_libraries(tandem_${name} INTERFACE tandem::flags ${ARG_DEPS})
  endif()
  add_library(tandem::${name} ALIAS tandem_${name})
endfunction()
