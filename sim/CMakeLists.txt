# sim/: the MuJoCo plant and simulated drives/sensors. Depends on drivers and
# MuJoCo (and dynamics for scene data only).
tandem_library(sim
  SOURCES mujoco_model.cpp scene.cpp plant.cpp tip_friction.cpp team_plant.cpp
  DEPS tandem::error tandem::drivers Eigen3::Eigen mujoco::mujoco)
# The scene URDF is spliced as XML with TinyXML, the XML library urdfdom
# brings on Debian 12 (liburdfdom-dev depends on libtinyxml-dev).
find_path(TINYXML_INCLUDE_DIR tinyxml.h REQUIRED)
find_library(TINYXML_LIBRARY tinyxml REQUIRED)
target_include_directories(tandem_sim SYSTEM PRIVATE ${TINYXML_INCLUDE_DIR})
target_link_libraries(tandem_sim PRIVATE ${TINYXML_LIBRARY})
add_subdirectory(vehicle)
add_subdirectory(team)
