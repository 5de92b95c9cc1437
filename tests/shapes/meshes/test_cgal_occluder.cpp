// CGAL AABB occluder on known geometry. Oracle: a sphere mesh of radius R inscribed in the true
// sphere (sagitta at level 5 ≈ R·θ²/8 with θ ≈ 0.0346 rad: ≈ 260 m), so segments missing the
// sphere by 100 km or crossing its centre have unambiguous answers.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <vector>

#include "lnss/core/constants.hpp"
#include "lnss/shapes/builders.hpp"
#include "lnss/shapes/cgal_occluder.hpp"

using namespace lnss;
using namespace lnss::shapes;

TEST(CgalOccluder, SphereBlocksThroughClearsOutsideAndEndsInside) {
  const double R = constants::kMoonMeanRadius_m;
  CgalAabbOccluder occ(tessellateEllipsoid(constants::kWgs84A_m, constants::kWgs84B_m, 4, FrameId::ITRF),
                       tessellateSphere(R, 5, FrameId::MoonME));
  BodyPose earth, moon;
  earth.translation_m = Eigen::Vector3d(-384400e3, 0, 0);
  moon.rotation = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  occ.setPoses(earth, moon);
  const double off = R + 100e3;
  std::vector<Segment> segs = {
      {{-2 * R, 0, 0}, {2 * R, 0, 0}},         // through the centre
      {{-2 * R, off, 0}, {2 * R, off, 0}},     // 100 km above the limb
      {{0, 0, -2 * R}, {0, 0, off}},           // crosses both poles, ends 100 km above
      {{-2 * R, 0, 0}, {0, 0, 0}},             // ends inside
      {{0, 0, 0}, {10, 0, 0}},                 // wholly inside
      {{-2 * R, 0, off}, {2 * R, 0, off}},     // 100 km above the pole
      {{-384400e3 - 8e6, 0, 0}, {0, 2 * R, 0}},  // starts beyond the Earth: Earth first
      {{0, off, 0}, {0, 2 * R, 0}},            // above the surface, pointing away
  };
  std::vector<Blocker> out(segs.size());
  occ.occluded(segs, out);
  const std::vector<Blocker> expected = {Blocker::Moon, Blocker::None, Blocker::Moon,
                                         Blocker::Moon, Blocker::Moon, Blocker::None,
                                         Blocker::Earth, Blocker::None};
  for (std::size_t i = 0; i < segs.size(); ++i) EXPECT_EQ(out[i], expected[i]) << "segment " << i;
  std::vector<Blocker> wrong(1);
  EXPECT_THROW(occ.occluded(segs, wrong), std::invalid_argument);
}
