# facexfer_render: OSMesa offscreen rendering. The only target that sees OSMesa/GL.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

add_library(facexfer_render STATIC camera.cpp offscreen_renderer.cpp back_project.cpp visible_inside_out.cpp zbuffer.cpp)
facexfer_module(render ${PROJECT_SOURCE_DIR})
target_link_libraries(facexfer_render PUBLIC facexfer_core PRIVATE PkgConfig::OSMESA $<BUILD_INTERFACE:facexfer_warnings>)
