#include "lnss/pipeline/body_shapes.hpp"

#include <tbb/parallel_invoke.h>

#include "lnss/core/constants.hpp"
#include "lnss/core/error.hpp"
#include "lnss/shapes/analytic_occluder.hpp"
#include "lnss/shapes/builders.hpp"
#include "lnss/shapes/cgal_occluder.hpp"
#include "lnss/shapes/dem.hpp"
#include "lnss/shapes/embree_occluder.hpp"
#include "lnss/shapes/mesh_check.hpp"
#include "lnss/shapes/mesh_io.hpp"

namespace lnss::pipeline {

namespace {
// The Moon's mesh of the scene's choice (sphere, DEM surface or imported mesh).
void buildMoon(const scene::ShapesChoice& sh, BodyShapes& b) {
  switch (sh.moon) {
    case scene::ShapesChoice::Moon::Sphere:
      b.moon = shapes::tessellateSphere(constants::kMoonMeanRadius_m, sh.moon_mesh_level, FrameId::MoonME);
      break;
    case scene::ShapesChoice::Moon::Dem: {
      // One global grid and/or polar caps (label-driven projections), meshed as one surface.
      std::vector<shapes::Dem> dems;
      for (const auto& label : sh.moon_dem) {
        b.files.push_back(loadedFile("moon_dem_label", label));
        dems.push_back(shapes::readPds3Dem(label));
      }
      const shapes::DemSurface surface = shapes::DemSurface::of(std::move(dems));
      b.moon = shapes::surfaceToMesh(surface, sh.moon_dem_decimation, FrameId::MoonME);
      b.moon_dem_coverage = surface.coverage();
      break;
    }
    case scene::ShapesChoice::Moon::Mesh: {
      b.files.push_back(loadedFile("moon_mesh", sh.moon_mesh));
      shapes::MeshImportSettings mi;
      mi.unit_m = sh.moon_mesh_unit_m;
      mi.frame = sh.moon_mesh_frame;
      b.moon = shapes::importMesh(sh.moon_mesh, mi);
      break;
    }
  }
}
}  // namespace

BodyShapes buildBodyShapes(const scene::SceneSettings& scene) {
  const scene::ShapesChoice& sh = scene.shapes;
  BodyShapes b;
  b.earth_grazing_altitude_m = sh.earth_grazing_altitude_m;
  // The two bodies are built and checked side by side (the CGAL checks are single-threaded,
  // ~0.1-0.3 s each, paid by every command at start-up); repairs are listed Earth first.
  std::vector<std::string> earth_repairs, moon_repairs;
  const auto check = [](shapes::TriangleMesh& mesh, double radius_m, std::vector<std::string>& repairs) {
    const shapes::MeshReport rep = shapes::checkMesh(mesh, /*repair=*/true, radius_m);
    for (const std::string& r : rep.repairs) repairs.push_back(mesh.name + ": " + r);
  };
  tbb::parallel_invoke(
      [&] {
        b.earth = shapes::tessellateEllipsoid(constants::kWgs84A_m, constants::kWgs84B_m, sh.earth_mesh_level, FrameId::ITRF,
                                              sh.earth_grazing_altitude_m);
        check(b.earth, constants::kWgs84A_m, earth_repairs);
      },
      [&] {
        buildMoon(sh, b);
        check(b.moon, constants::kMoonMeanRadius_m, moon_repairs);
      });
  b.repairs = std::move(earth_repairs);
  b.repairs.insert(b.repairs.end(), moon_repairs.begin(), moon_repairs.end());
  return b;
}

nlohmann::json BodyShapes::provenance() const {
  return {{"earth", earth.name + ", " + std::to_string(earth.size()) + " triangles"},
          {"moon", moon.name + ", " + std::to_string(moon.size()) + " triangles"},
          {"earth_grazing_altitude_m", earth_grazing_altitude_m},
          {"mesh_repairs", repairs},
          {"files", toJson(files)}};
}

OcclusionEngine occlusionEngineFromString(std::string_view name) {
  if (name == "analytic") return OcclusionEngine::Analytic;
  if (name == "embree") return OcclusionEngine::Embree;
  if (name == "cgal") return OcclusionEngine::Cgal;
  throw UsageError("--engine: expected embree, analytic or cgal, got '" + std::string(name) + "'");
}

std::unique_ptr<shapes::Occluder> makeOccluder(OcclusionEngine engine, const BodyShapes& bodies) {
  switch (engine) {
    case OcclusionEngine::Analytic: {
      shapes::AnalyticOccluderSettings a;
      a.earth_inflation_m = bodies.earth_grazing_altitude_m;
      return std::make_unique<shapes::AnalyticOccluder>(a);
    }
    case OcclusionEngine::Embree:
      return std::make_unique<shapes::EmbreeOccluder>(bodies.earth, bodies.moon, shapes::EmbreeOccluderSettings{});
    case OcclusionEngine::Cgal:
      return std::make_unique<shapes::CgalAabbOccluder>(bodies.earth, bodies.moon);
  }
  throw UsageError("makeOccluder: unknown engine");
}

}  // namespace lnss::pipeline
