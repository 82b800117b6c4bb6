# deploy/: what `cmake --install` puts on an onboard PC and how CPack packs it
# into Debian packages (scripts/package; docs/deploy.md). Two components:
#   runtime -> package "tandem": the controller, side process, tools, the LCM
#              types jar and scripts, robot descriptions, examples, docs, the
#              systemd units; no MuJoCo.
#   sim     -> package "tandem-sim": tandem-sim, which links MuJoCo.
# Layout (FHS, Debian 12): programs in /usr/bin, helpers of the units in
# /usr/lib/tandem, data in /usr/share/tandem, units in /lib/systemd/system.
# Nothing is installed into /etc/tandem/<vehicle>/: those files are the
# operator's (docs/deploy.md "Why CPack, and who owns /etc/tandem").
include(GNUInstallDirs)

set(TANDEM_SHARE_DIR ${CMAKE_INSTALL_DATADIR}/tandem)
set(TANDEM_LIBEXEC_DIR lib/tandem)
# /lib/systemd/system and /lib/udev/rules.d on Debian 12 (merged /usr: both work).
set(TANDEM_UNIT_DIR /lib/systemd/system CACHE STRING "where the systemd units go")
set(TANDEM_UDEV_DIR /lib/udev/rules.d CACHE STRING "where the udev rule goes")

# Absolute installed paths, substituted into the units and the wrappers.
if(IS_ABSOLUTE "${CMAKE_INSTALL_PREFIX}")
  set(_prefix "${CMAKE_INSTALL_PREFIX}")
endif()
set(TANDEM_BINDIR_ABS ${_prefix}/${CMAKE_INSTALL_BINDIR})
set(TANDEM_LIBEXEC_ABS ${_prefix}/${TANDEM_LIBEXEC_DIR})
set(TANDEM_SHARE_ABS ${_prefix}/${TANDEM_SHARE_DIR})

# --- programs --------------------------------------------------------------
set(_runtime_apps tandem-rt tandem-side tandem-gains tandem-canbus tandem-dyn tandem-team tandem-version
    tandem-host-check)
foreach(app ${_runtime_apps})
  if(TARGET ${app})
    install(TARGETS ${app} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
  endif()
endforeach()
if(TARGET tandem-sim)
  install(TARGETS tandem-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT sim)
endif()

# --- LCM types: the jar for lcm-spy, the .lcm files for scripts/plot -------
if(TARGET tandem_types_jar)
  install(FILES ${PROJECT_BINARY_DIR}/msgs/tandem_types.jar DESTINATION ${TANDEM_SHARE_DIR}/java COMPONENT runtime)
endif()
file(GLOB _lcm_files ${PROJECT_SOURCE_DIR}/msgs/*.lcm)
install(FILES ${_lcm_files} DESTINATION ${TANDEM_SHARE_DIR}/msgs COMPONENT runtime)

# --- scripts: the repository's own, unchanged, in <share>/scripts; the
# wrappers in bin/ tell them where the installed jar, .lcm files and the
# recordings are (TANDEM_* variables; the scripts default to the repository).
install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/lcm-spy ${PROJECT_SOURCE_DIR}/scripts/record
                 ${PROJECT_SOURCE_DIR}/scripts/plot ${PROJECT_SOURCE_DIR}/scripts/lcm-route
        DESTINATION ${TANDEM_SHARE_DIR}/scripts COMPONENT runtime)
foreach(tool lcm-spy record plot)
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/bin/tandem-tool.in ${CMAKE_CURRENT_BINARY_DIR}/bin/tandem-${tool} @ONLY)
endforeach()
install(PROGRAMS ${CMAKE_CURRENT_BINARY_DIR}/bin/tandem-lcm-spy ${CMAKE_CURRENT_BINARY_DIR}/bin/tandem-record
                 ${CMAKE_CURRENT_BINARY_DIR}/bin/tandem-plot ${CMAKE_CURRENT_SOURCE_DIR}/bin/tandem-exit-name
        DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
install(PROGRAMS ${CMAKE_CURRENT_SOURCE_DIR}/bin/tandem-rt-exec ${CMAKE_CURRENT_SOURCE_DIR}/bin/tandem-unit-stopped
        DESTINATION ${TANDEM_LIBEXEC_DIR} COMPONENT runtime)

# --- robot descriptions and robot types (the defaults vehicle files name) ---
file(GLOB _urdfs ${PROJECT_SOURCE_DIR}/config/robots/*.urdf)
install(FILES ${_urdfs} ${PROJECT_SOURCE_DIR}/config/robots/README.md
        DESTINATION ${TANDEM_SHARE_DIR}/robots COMPONENT runtime)
file(GLOB _robot_types ${PROJECT_SOURCE_DIR}/config/robot_types/*.toml)
install(FILES ${_robot_types} DESTINATION ${TANDEM_SHARE_DIR}/robot_types COMPONENT runtime)

# --- examples: vehicle and team files, never live configuration. The
# vehicle files' `robot_type = "../robot_types/..."` becomes the installed
# absolute path, so a copy in /etc/tandem/<vehicle>/vehicle.toml reads as is.
file(GLOB _vehicles ${PROJECT_SOURCE_DIR}/config/vehicles/*.toml)
foreach(v ${_vehicles})
  get_filename_component(_name ${v} NAME)
  file(READ ${v} _text)
  string(REGEX REPLACE "robot_type = \"\\.\\./robot_types/" "robot_type = \"${TANDEM_SHARE_ABS}/robot_types/"
                       _text "${_text}")
  file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/examples/vehicles/${_name} CONTENT "${_text}")
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/examples/vehicles/${_name}
          DESTINATION ${TANDEM_SHARE_DIR}/examples/vehicles COMPONENT runtime)
endforeach()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_vehicles})
file(GLOB _teams ${PROJECT_SOURCE_DIR}/config/teams/*.toml)
install(FILES ${_teams} DESTINATION ${TANDEM_SHARE_DIR}/examples/teams COMPONENT runtime)
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/tandem.env DESTINATION ${TANDEM_SHARE_DIR}/examples COMPONENT runtime)

# --- configuration the package owns: one conffile (dpkg keeps its edits) ---
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/tandem.env DESTINATION /etc/tandem COMPONENT runtime)

# --- systemd units and the udev rule ---------------------------------------
file(GLOB _units ${CMAKE_CURRENT_SOURCE_DIR}/systemd/*.in)
foreach(u ${_units})
  get_filename_component(_unit ${u} NAME)
  string(REGEX REPLACE "\\.in$" "" _unit ${_unit})
  configure_file(${u} ${CMAKE_CURRENT_BINARY_DIR}/systemd/${_unit} @ONLY)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/systemd/${_unit} DESTINATION ${TANDEM_UNIT_DIR} COMPONENT runtime)
endforeach()
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/udev/60-tandem.rules DESTINATION ${TANDEM_UDEV_DIR} COMPONENT runtime)

# --- docs --------------------------------------------------------------------
file(GLOB _docs ${PROJECT_SOURCE_DIR}/docs/*.md)
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${_docs} DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT runtime)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/tandem-sim COMPONENT sim)

include(${CMAKE_CURRENT_SOURCE_DIR}/TandemPackage.cmake)
