// lnss/core/state.hpp — position and velocity, the small value every provider returns.
//
// A PosVel carries no frame or epoch by itself: it is the payload of a StateVector
// (lnss/frames/frames.hpp), which does. Units: metres and metres per second.
#pragma once

#include <Eigen/Core>

namespace lnss {

struct PosVel {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();    //!< [m]
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();  //!< [m/s]

  PosVel operator+(const PosVel& o) const {
    return {position_m + o.position_m, velocity_mps + o.velocity_mps};
  }
  PosVel operator-(const PosVel& o) const {
    return {position_m - o.position_m, velocity_mps - o.velocity_mps};
  }
  PosVel operator-() const { return {-position_m, -velocity_mps}; }
};

}  // namespace lnss
