# robot/: one vehicle's controller at run time.
#  tandem::robot       the hardware interface (RobotBus; CanRobotBus: NMT,
#                      CiA 402 state machines, PDOs, watchdogs) and the task
#                      execution around the whole-body controller
#                      (WbcController, the task report), a scene's task or
#                      this vehicle's part of a team task (TeamTask)
#  tandem::robot_loop  the 1 kHz cycle (ControlLoop); it reads the RT guard's
#                      counters, so it links tandem::rt_guard, which only
#                      tandem-rt and the loop's own test may link
tandem_library(robot
  SOURCES can_robot_bus.cpp wbc_controller.cpp team_task.cpp team_inbox.cpp task_report.cpp
  DEPS tandem::ipc tandem::vehicle tandem::scene tandem::team tandem::cooperation tandem::drivers tandem::rt
       tandem::control
       tandem::dynamics_urdf nlohmann_json::nlohmann_json)
tandem_library(robot_loop
  SOURCES control_loop.cpp
  DEPS tandem::robot tandem::rt_guard)
