# Body shapes and line-of-sight occlusion: meshes (ellipsoid, sphere, DEM, assimp import), CGAL
# checks / repair / simplification / AABB reference, the analytic and Embree occluders.
# No Embree or CGAL type leaves this folder. CGAL's heavy headers stay in few translation units.
file(GLOB LNSS_SHAPES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
lnss_add_module(shapes SOURCES ${LNSS_SHAPES_SOURCES} LINKS lnss::frames
                PRIVATE_LINKS ${LNSS_SHAPES_PRIVATE_LINKS})
