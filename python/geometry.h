// What the module's Trajectory holds (geometry.cpp binds it).
#pragma once

#include "objscan/core/trajectory.h"

namespace objscan::python {

struct TrajectoryData {
  Trajectory poses;
};

}  // namespace objscan::python
