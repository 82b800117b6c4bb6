#include "sim/vehicle/vehicle_plant.hpp"

#include <mujoco/mujoco.h>

namespace tandem::sim {

double SinglePlant::joint_inertia(int j) const {
  // MuJoCo's joint-space inertia diagonal, from the last step's forward pass.
  const mjModel* m = plant_.model();
  return plant_.data()->qM[m->dof_Madr[j]];
}

}  // namespace tandem::sim
