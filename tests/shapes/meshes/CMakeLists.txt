# Meshes: builders, CGAL checks / repairs / simplification, assimp import, CGAL AABB occluder
# (unit); the LOLA LDEM_4 reader and terrain mesh (validation, needs /work/shared/reference).
lnss_add_test(shapes_meshes SOURCES test_builders.cpp test_mesh_check.cpp test_mesh_io.cpp
              test_cgal_occluder.cpp LINKS lnss::shapes)
lnss_add_test(shapes_dem SOURCES test_dem.cpp LINKS lnss::shapes LABELS validation)
