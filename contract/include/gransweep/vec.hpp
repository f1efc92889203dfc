// Small vector types shared by the kernel.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace gransweep {

using Vec3 = Eigen::Vector3d;

}  // namespace gransweep
