# msgs/: LCM message types. C++ headers (lcm-gen -x) and, when a JDK is
# present, a jar of the Java types for lcm-spy (lcm-gen -j) are generated into
# the build tree; nothing generated is committed.
file(GLOB TANDEM_LCM_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.lcm)
set(TANDEM_LCM_CPP_DIR ${CMAKE_CURRENT_BINARY_DIR}/cpp)
set(TANDEM_LCM_JAVA_DIR ${CMAKE_CURRENT_BINARY_DIR}/java)

set(_headers "")
foreach(lcm ${TANDEM_LCM_FILES})
  get_filename_component(stem ${lcm} NAME_WE)
  list(APPEND _headers ${TANDEM_LCM_CPP_DIR}/tandem/${stem}.hpp)
endforeach()
add_custom_command(OUTPUT ${_headers}
  COMMAND ${LCM_GEN} -x --cpp-hpath ${TANDEM_LCM_CPP_DIR} ${TANDEM_LCM_FILES}
  DEPENDS ${TANDEM_LCM_FILES}
  COMMENT "lcm-gen -x: C++ message types")
add_custom_target(tandem_msgs_gen DEPENDS ${_headers})

add_library(tandem_msgs INTERFACE)
add_library(tandem::msgs ALIAS tandem_msgs)
add_dependencies(tandem_msgs tandem_msgs_gen)
target_include_directories(tandem_msgs SYSTEM INTERFACE ${TANDEM_LCM_CPP_DIR})
target_link_libraries(tandem_msgs INTERFACE PkgConfig::LCM)
# lcm-gen's decode() declares `int64_t msg_hash;` and fills it through a
# pointer in __int64_t_decode_array, returning early on a short buffer; GCC 12
# cannot follow that and warns. A false positive in generated code we may not
# edit (STYLE.md 22).
target_compile_options(tandem_msgs INTERFACE -Wno-maybe-uninitialized)
# UBSan's vptr check fires inside LCM's own lcm-cpp-impl.hpp (the dispatch
# callback cb_func of every C++ subscription), reproduced by a 20-line
# program with no tandem code; ASan, and UBSan without vptr, are clean there.
# Only code that uses LCM loses that one sub-check.
if(TANDEM_SANITIZE)
  target_compile_options(tandem_msgs INTERFACE -fno-sanitize=vptr)
endif()

find_package(Java COMPONENTS Development QUIET)
if(Java_FOUND AND EXISTS /usr/share/java/lcm.jar)
  set(TANDEM_TYPES_JAR ${CMAKE_CURRENT_BINARY_DIR}/tandem_types.jar)
  add_custom_command(OUTPUT ${TANDEM_TYPES_JAR}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${TANDEM_LCM_JAVA_DIR} ${CMAKE_CURRENT_BINARY_DIR}/classes
    COMMAND ${LCM_GEN} -j --jpath ${TANDEM_LCM_JAVA_DIR} ${TANDEM_LCM_FILES}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/classes
    COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -cp /usr/share/java/lcm.jar
            -d ${CMAKE_CURRENT_BINARY_DIR}/classes ${TANDEM_LCM_JAVA_DIR}/tandem/*.java
    COMMAND ${Java_JAR_EXECUTABLE} cf ${TANDEM_TYPES_JAR} -C ${CMAKE_CURRENT_BINARY_DIR}/classes .
    DEPENDS ${TANDEM_LCM_FILES}
    COMMENT "lcm-gen -j + javac: tandem_types.jar for lcm-spy")
  add_custom_target(tandem_types_jar ALL DEPENDS ${TANDEM_TYPES_JAR})
else()
  message(STATUS "No JDK found: the lcm-spy types jar will not be built")
endif()
