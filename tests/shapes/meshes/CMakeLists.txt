# Meshes: builders, CGAL checks / repairs / simplification, assimp import, CGAL AABB occluder
# (unit); polar stereographic DEMs and the DEM surface mesh on small generated files (unit); the
# LOLA LDEM_4 reader and terrain mesh (validation, needs /work/shared/reference).
lnss_add_test(shapes_meshes SOURCES test_builders.cpp test_mesh_check.cpp test_mesh_io.cpp
              test_cgal_occluder.cpp LINKS lnss::shapes)
lnss_add_test(shapes_dem_polar SOURCES test_dem_polar.cpp LINKS lnss::shapes nlohmann_json::nlohmann_json)
lnss_add_test(shapes_dem SOURCES test_dem.cpp LINKS lnss::shapes LABELS validation)
