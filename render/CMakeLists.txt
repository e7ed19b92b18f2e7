# The headless renderer: OSMesa GL context, shaders from shaders/, Dear ImGui overlay,
# PNG frames. Depends on the engine (snapshots, key-table types); the engine does not
# depend on it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
find_package(PNG REQUIRED)

# Dear ImGui's OpenGL3 backend, compiled here against libOSMesa: the prebuilt one in
# libimgui.a loads GL through libGL.so.1, which knows nothing of an OSMesa context
# ("Failed to initialize OpenGL loader!"). Debian ships its source with libimgui-dev.
set(MAGCHAIN_IMGUI_BACKEND_DIR "/usr/share/doc/libimgui-dev/examples/backends" CACHE PATH
    "Folder with Dear ImGui's imgui_impl_opengl3.cpp (Debian package libimgui-dev)")
set(MAGCHAIN_IMGUI_BACKEND_SRC "${MAGCHAIN_IMGUI_BACKEND_DIR}/imgui_impl_opengl3.cpp")
if(NOT EXISTS "${MAGCHAIN_IMGUI_BACKEND_SRC}")
  message(FATAL_ERROR
    "Dear ImGui's OpenGL3 backend source is missing: ${MAGCHAIN_IMGUI_BACKEND_SRC}\n"
    "It ships with the Debian package libimgui-dev (apt-get install --reinstall libimgui-dev; "
    "minimal images may strip /usr/share/doc: see /etc/dpkg/dpkg.cfg.d/). "
    "Or point -DMAGCHAIN_IMGUI_BACKEND_DIR=... at a folder holding imgui_impl_opengl3.cpp of ImGui 1.86.")
endif()
add_library(magchain_imgui_gl3 OBJECT "${MAGCHAIN_IMGUI_BACKEND_SRC}")
# Third-party code: no -Werror, no project warnings; GL comes from render/gl.hpp.
target_compile_definitions(magchain_imgui_gl3 PRIVATE IMGUI_IMPL_OPENGL_LOADER_CUSTOM)
target_compile_options(magchain_imgui_gl3 PRIVATE -w -include "${CMAKE_CURRENT_SOURCE_DIR}/gl.hpp")
target_include_directories(magchain_imgui_gl3 SYSTEM PRIVATE /usr/include/imgui/backends)
target_link_libraries(magchain_imgui_gl3 PRIVATE PkgConfig::IMGUI)
set_target_properties(magchain_imgui_gl3 PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(magchain_render STATIC
  render_settings.cpp image.cpp colormap.cpp implied_flow.cpp sph_slice_field.cpp sph_slice_rows.cpp field_pixels.cpp field_pixels_rows.cpp axis_ticks.cpp flow_marks.cpp osmesa_context.cpp framebuffer.cpp renderer.cpp chart.cpp
  data_dir.cpp
  $<TARGET_OBJECTS:magchain_imgui_gl3>)
magchain_precompile(magchain_render)
# sph_slice_rows.cpp and field_pixels_rows.cpp compile themselves once per SIMD target
# (Highway's foreach_target), for the same targets as the engine's pair passes
# (engine/CMakeLists.txt), whose run-time choice they share.
set_source_files_properties(sph_slice_rows.cpp field_pixels_rows.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON
  COMPILE_DEFINITIONS "HWY_COMPILE_ALL_ATTAINABLE;HWY_DISABLED_TARGETS=HWY_SSSE3")
target_include_directories(magchain_render PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(magchain_render SYSTEM PRIVATE ${IMGUI_INCLUDE_DIRS} ${OSMESA_INCLUDE_DIRS})
# The shaders are found at run time in share/magchain/shaders beside the executable's
# folder (render/data_dir.hpp); the top-level CMakeLists.txt copies them there.
# libOSMesa exports the whole GL API; do not also link libGL.
target_link_libraries(magchain_render PUBLIC magchain_engine PRIVATE PkgConfig::OSMESA PkgConfig::IMGUI PNG::PNG hwy::hwy
  fmt::fmt magchain_warnings)
