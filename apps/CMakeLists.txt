# apps/: the executables: argument parsing and wiring; the product code is in
# the libraries they link (docs/ARCHITECTURE.md).
add_executable(tandem-version tandem-version/main.cpp)
target_link_libraries(tandem-version PRIVATE tandem::vehicle tandem::dynamics tandem::sim tandem::msgs)
target_compile_definitions(tandem-version PRIVATE
  TANDEM_VERSION="${PROJECT_VERSION}" TANDEM_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
  TANDEM_NATIVE_FLAG=$<BOOL:${TANDEM_NATIVE}>)

# Later apps (tandem-dyn, tandem-rt, tandem-canbus, ...) add their folders here.
file(GLOB _app_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/tandem-*)
foreach(dir ${_app_dirs})
  if(EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
