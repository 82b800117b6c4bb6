# CPack: the Debian packages "tandem" (component runtime) and "tandem-sim"
# (component sim), built by scripts/package. Why CPack and not debian/, and
# how /etc/tandem survives upgrades and removal: docs/deploy.md.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME tandem)
set(CPACK_PACKAGE_VENDOR "tandem")
set(CPACK_PACKAGE_CONTACT "tandem maintainers <tandem@localhost>")
set(CPACK_PACKAGE_VERSION ${TANDEM_PACKAGE_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "hard real-time controller for mobile manipulators")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL runtime)
if(TARGET tandem-sim)
  list(APPEND CPACK_COMPONENTS_ALL sim)
endif()
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
if(CMAKE_SYSTEM_PROCESSOR STREQUAL "aarch64")
  set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE arm64)
else()
  set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE amd64)
endif()

# Shared-library dependencies: dpkg-shlibdeps on a native build. A cross
# build has the arm64 libraries in a sysroot that dpkg does not know, so
# there the same Debian 12 packages are named explicitly; tests/deploy
# (--long) checks that this list matches what dpkg-shlibdeps finds for amd64.
set(TANDEM_RUNTIME_SHLIBS "libc6 (>= 2.36), libgcc-s1 (>= 3.0), libstdc++6 (>= 12), liblcm1 (>= 1.3.1), libsodium23 (>= 1.0.18), liburdfdom-model3.0 (>= 3.0.1), libconsole-bridge1.0 (>= 1.0.1), libtomlplusplus3 (>= 3.3.0)")
set(TANDEM_SIM_SHLIBS "libc6 (>= 2.36), libgcc-s1 (>= 3.0), libstdc++6 (>= 12), libmujoco2.2.2 (>= 2.2.2), libtinyxml2.6.2v5 (>= 2.6.2), liburdfdom-model3.0 (>= 3.0.1), libconsole-bridge1.0 (>= 1.0.1), libtomlplusplus3 (>= 3.3.0)")
# (Not CMAKE_CROSSCOMPILING: a toolchain file that sets CMAKE_SYSTEM_NAME,
# as toolchain/x86_64-linux-gnu.cmake does, makes that true even natively.)
if(NOT CMAKE_SYSTEM_PROCESSOR STREQUAL CMAKE_HOST_SYSTEM_PROCESSOR)
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS OFF)
  set(_rt_shlibs "${TANDEM_RUNTIME_SHLIBS}, ")
  set(_sim_shlibs "${TANDEM_SIM_SHLIBS}, ")
else()
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
  set(_rt_shlibs "")
  set(_sim_shlibs "")
endif()

# tandem: what the vehicle runs. python3: the units' helpers and tandem-plot;
# adduser: the system user; liblcm-bin: lcm-logger for tandem-record@;
# iproute2: the LCM multicast route. Java and matplotlib only for
# tandem-lcm-spy and tandem-plot (recommended, not needed to drive).
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME tandem)
set(CPACK_DEBIAN_RUNTIME_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_DEPENDS "${_rt_shlibs}python3 (>= 3.11), adduser, liblcm-bin, iproute2")
set(CPACK_DEBIAN_RUNTIME_PACKAGE_RECOMMENDS
    "openjdk-17-jre-headless | java17-runtime-headless, liblcm-java, libjchart2d-java, python3-matplotlib, rt-tests, can-utils")
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SUGGESTS "tandem-sim")
set(CPACK_COMPONENT_RUNTIME_DESCRIPTION
    "tandem: controller (tandem-rt), side process, tools, systemd units\n\
tandem-rt runs one vehicle's 1 kHz SCHED_FIFO control loop over CAN; tandem-side\n\
publishes its telemetry and accepts authenticated gains over LCM. Configuration\n\
lives in /etc/tandem/<vehicle>/, keys in /etc/tandem/keys/ (docs: /usr/share/doc/tandem).")
set(CPACK_DEBIAN_RUNTIME_PACKAGE_CONTROL_EXTRA
    ${CMAKE_CURRENT_SOURCE_DIR}/debian/conffiles ${CMAKE_CURRENT_SOURCE_DIR}/debian/postinst
    ${CMAKE_CURRENT_SOURCE_DIR}/debian/prerm ${CMAKE_CURRENT_SOURCE_DIR}/debian/postrm)

# tandem-sim: the MuJoCo plant, for the lab and the test rig, not the vehicle.
set(CPACK_DEBIAN_SIM_PACKAGE_NAME tandem-sim)
set(CPACK_DEBIAN_SIM_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_SIM_PACKAGE_DEPENDS "${_sim_shlibs}tandem (= ${TANDEM_PACKAGE_VERSION})")
set(CPACK_COMPONENT_SIM_DESCRIPTION
    "tandem simulator (tandem-sim, MuJoCo)\n\
The simulated vehicle: the MuJoCo plant behind simulated CiA 402 drives on the\n\
simulated CAN bus. Not needed on a vehicle.")

include(CPack)
