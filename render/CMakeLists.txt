# Off-screen rendering (OSMesa, llvmpipe). The drawing layer (renderer, figures, overlay) takes
# plain data (meshes, poses, polylines, markers, cameras), so tests and benchmarks can feed it
# synthetic scenes; the views (views.cpp) compute that data from the pipeline. FreeType draws
# the text, libpng writes and reads PNG, stb_image decodes the JPEG texture maps.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(FREETYPE REQUIRED IMPORTED_TARGET freetype2)
pkg_check_modules(LIBPNG REQUIRED IMPORTED_TARGET libpng)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
file(GLOB LNSS_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
lnss_add_module(render SOURCES ${LNSS_RENDER_SOURCES} LINKS lnss::pipeline lnss::shapes lnss::core
                PRIVATE_LINKS PkgConfig::OSMESA PkgConfig::FREETYPE PkgConfig::LIBPNG PkgConfig::STB)
# The GL entry points come from libOSMesa itself (it exports the GL 4.5 API).
target_compile_definitions(lnss_render PRIVATE GL_GLEXT_PROTOTYPES)
