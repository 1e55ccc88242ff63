# The viewer, in four folders:
#   state/     apathy_viewer_state: the GL-free state (panels' actions, camera, undo, files, scenes)
#   render/    apathy_viewer_render: the one renderer, for the window and the offscreen buffer alike; it
#              calls the current context's GL functions and links no GL library, no ImGui
#   ui/        apathy_viewer_ui: the Dear ImGui panels over the state (and ImGui's GL3 backend)
#   programs/  apathy-viewer (GLFW window, libGL) and apathy-render (OSMesa, headless), each
#              bringing its own GL. Never both in one executable.
find_package(glfw3 3.3 CONFIG REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
set(OpenGL_GL_PREFERENCE GLVND)
find_package(OpenGL REQUIRED COMPONENTS OpenGL)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

add_library(apathy_viewer_state STATIC
  state/app_state.cpp state/camera.cpp state/files.cpp state/history.cpp state/vertex_materials.cpp state/requests.cpp state/scene.cpp)
# The scene reader takes integers through the library's own checked helper (core/internal/).
target_include_directories(apathy_viewer_state PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/state PRIVATE ${PROJECT_SOURCE_DIR}/core/internal)
# Opening a model goes through the programs' shared sources (app/: --data, --model, builtin).
target_link_libraries(apathy_viewer_state PUBLIC apathy_core glm::glm PRIVATE apathy_app nlohmann_json::nlohmann_json)

# Shaders are embedded into the binary at build time.
set(APATHY_SHADERS ${PROJECT_SOURCE_DIR}/shaders/mesh.vert ${PROJECT_SOURCE_DIR}/shaders/mesh.frag
                    ${PROJECT_SOURCE_DIR}/shaders/photo.vert ${PROJECT_SOURCE_DIR}/shaders/photo.frag)
string(REPLACE ";" "|" APATHY_SHADER_LIST "${APATHY_SHADERS}")  # one argument on the command line
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/shader_sources.cpp
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/shader_sources.cpp "-DSHADERS=${APATHY_SHADER_LIST}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/render/embed_shaders.cmake
  VERBATIM
  DEPENDS ${APATHY_SHADERS} ${CMAKE_CURRENT_SOURCE_DIR}/render/embed_shaders.cmake
  COMMENT "Embedding shaders")

add_library(apathy_viewer_render STATIC
  render/renderer.cpp render/mesh_view.cpp render/framebuffer.cpp render/thumbnails.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/shader_sources.cpp)
target_compile_definitions(apathy_viewer_render PUBLIC GL_GLEXT_PROTOTYPES)
target_include_directories(apathy_viewer_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/render)
target_link_libraries(apathy_viewer_render PUBLIC apathy_viewer_state PRIVATE PkgConfig::STB)

# Dear ImGui's OpenGL 3 backend, compiled here: libimgui's copy loads libGL at run time, which
# fails under OSMesa; ours calls the current context's functions directly.
set(IMGUI_GL3_BACKEND /usr/share/doc/libimgui-dev/examples/backends/imgui_impl_opengl3.cpp)
add_library(apathy_imgui_gl3 OBJECT ${IMGUI_GL3_BACKEND})
target_compile_definitions(apathy_imgui_gl3 PRIVATE IMGUI_IMPL_OPENGL_LOADER_CUSTOM GL_GLEXT_PROTOTYPES)
target_compile_options(apathy_imgui_gl3 PRIVATE -include GL/gl.h -w)
target_include_directories(apathy_imgui_gl3 PRIVATE /usr/include/imgui /usr/include/imgui/backends)

add_library(apathy_viewer_ui STATIC
  ui/ui.cpp ui/ui_files.cpp ui/ui_plot.cpp ui/imgui_headless.cpp ui/layout_check.cpp $<TARGET_OBJECTS:apathy_imgui_gl3>)
target_include_directories(apathy_viewer_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/ui /usr/include/imgui)
target_link_libraries(apathy_viewer_ui PUBLIC apathy_viewer_state PkgConfig::IMGUI)

add_library(apathy_headless STATIC programs/headless.cpp programs/offscreen.cpp)
target_include_directories(apathy_headless PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/programs)
target_link_libraries(apathy_headless PUBLIC apathy_viewer_render apathy_viewer_ui PkgConfig::OSMESA)

# What both programs do before they draw: the model options, the starting state, failures.
add_library(apathy_viewer_startup STATIC programs/startup.cpp)
target_include_directories(apathy_viewer_startup PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/programs)
target_link_libraries(apathy_viewer_startup PUBLIC apathy_viewer_state apathy_app PRIVATE CLI11::CLI11)

add_executable(apathy-render programs/render_main.cpp)
target_link_libraries(apathy-render PRIVATE apathy_headless apathy_viewer_startup CLI11::CLI11)

add_executable(apathy-viewer programs/viewer_main.cpp)
target_link_libraries(apathy-viewer PRIVATE apathy_viewer_render apathy_viewer_ui apathy_viewer_startup glfw OpenGL::GL CLI11::CLI11)
install(TARGETS apathy-viewer apathy-render RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
