# drivers/: CAN buses, drive and sensor codecs. Depends on rt only.
tandem_library(drivers
  SOURCES
    can/frame.cpp can/can_bus.cpp can/bit_timing.cpp can/sim_bus.cpp
    can/bus_layout.cpp can/bus_load.cpp can/socket_can_bus.cpp can/candump.cpp can/bus_open.cpp can/can_link.cpp
    can/frame_names.cpp
    motor/canopen.cpp motor/cia402.cpp motor/pdo.cpp motor/drive_scaling.cpp
    motor/cia402_node.cpp motor/cst_drive.cpp motor/sim_drive.cpp motor/sdo_client.cpp
    motor/mit_codec.cpp motor/moteus_codec.cpp motor/odrive_codec.cpp
    motor/qdd_drive.cpp motor/sim_qdd_drive.cpp
    ft_sensor/ft_codec.cpp
  DEPS tandem::error tandem::rt)
# shm_open lives in librt on older glibc; harmless on newer ones.
target_link_libraries(tandem_drivers PUBLIC rt)
