// lnss/pipeline/body_shapes.hpp — the Earth and Moon meshes of a scene's [shapes], and the
// line-of-sight engines on them.
//
// Built only by the commands that cast lines of sight or draw the bodies (not by `lnss
// ephemeris` or `lnss orbit`): the WGS84 ellipsoid tessellated (optionally inflated by a grazing
// altitude), and a Moon that is the mean sphere, a LOLA DEM or any mesh assimp reads; each then
// checked (and repaired where possible) by CGAL.
//
//   const pipeline::BodyShapes bodies = pipeline::buildBodyShapes(env.scene());
//   auto occ = pipeline::makeOccluder(pipeline::OcclusionEngine::Embree, bodies);
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "lnss/pipeline/environment.hpp"
#include "lnss/scene/scene.hpp"
#include "lnss/shapes/dem.hpp"
#include "lnss/shapes/mesh.hpp"
#include "lnss/shapes/occluder.hpp"

namespace lnss::pipeline {

struct BodyShapes {
  shapes::TriangleMesh earth, moon;  //!< ITRF-fixed; MoonME- or MoonPA-fixed
  std::vector<std::string> repairs;  //!< what the CGAL checks repaired, per body (empty: clean)
  std::vector<LoadedFile> files;     //!< the DEM label or mesh file read, if any
  //! Where the Moon mesh has DEM terrain (moon = "dem" only): sites must stand inside it.
  std::optional<shapes::DemCoverage> moon_dem_coverage;
  double earth_grazing_altitude_m = 0.0;
  nlohmann::json provenance() const;
};

//! Builds (or reads) and CGAL-checks the meshes of the scene's [shapes]. InputError naming the
//! file for an unreadable DEM or mesh, or a Moon mesh of the wrong size.
BodyShapes buildBodyShapes(const scene::SceneSettings& scene);

enum class OcclusionEngine { Analytic, Embree, Cgal };
//! "analytic", "embree", "cgal" (UsageError for anything else).
OcclusionEngine occlusionEngineFromString(std::string_view name);

//! A line-of-sight engine on the bodies: analytic (the ellipsoid and sphere in double), Embree
//! (hybrid double shell + float cast) or CGAL (exact AABB tree, the reference).
std::unique_ptr<shapes::Occluder> makeOccluder(OcclusionEngine engine, const BodyShapes& bodies);

}  // namespace lnss::pipeline
