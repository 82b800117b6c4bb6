# cooperation/: the math of several robots carrying one object (THEORY.md 7):
# rigid grasp transfer, object model, augmented object, virtual linkage (G),
# each robot's decentralized share, the object as one robot infers it, and the
# two laws (decentralized per grasp, centralized baseline). Depends on dynamics
# and on control for the motion law f* (control::motion_command).
tandem_library(cooperation
  SOURCES grasp_transfer.cpp object_model.cpp augmented_object.cpp virtual_linkage.cpp decentralized_share.cpp
          object_estimate.cpp grasp_law.cpp centralized_law.cpp
  DEPS tandem::dynamics tandem::control)
