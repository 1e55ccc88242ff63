# The viewer: GL-free state and logic (apathy_viewer_logic), the one renderer (apathy_render_gl,
# linked against no GL library), and two executables that bring their own GL: apathy-viewer
# (GLFW window, libGL) and apathy-render (OSMesa, headless). Never both in one executable.
find_package(glfw3 3.3 CONFIG REQUIRED)
find_package(glm CONFIG REQUIRED)
set(OpenGL_GL_PREFERENCE GLVND)
find_package(OpenGL REQUIRED COMPONENTS OpenGL)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)

# Shaders are embedded into the binary at build time.
set(APATHY_SHADERS ${PROJECT_SOURCE_DIR}/shaders/mesh.vert ${PROJECT_SOURCE_DIR}/shaders/mesh.frag
                    ${PROJECT_SOURCE_DIR}/shaders/photo.vert ${PROJECT_SOURCE_DIR}/shaders/photo.frag)
string(REPLACE ";" "|" APATHY_SHADER_LIST "${APATHY_SHADERS}")  # one argument on the command line
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/shader_sources.cpp
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/shader_sources.cpp "-DSHADERS=${APATHY_SHADER_LIST}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  VERBATIM
  DEPENDS ${APATHY_SHADERS} ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  COMMENT "Embedding shaders")

add_library(apathy_viewer_logic STATIC app_state.cpp camera.cpp files.cpp history.cpp materials.cpp scene.cpp)
target_include_directories(apathy_viewer_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(apathy_viewer_logic PUBLIC apathy_core glm::glm PRIVATE nlohmann_json::nlohmann_json)

# Dear ImGui's OpenGL 3 backend, compiled here: libimgui's copy loads libGL at run time, which
# fails under OSMesa; ours calls the current context's functions directly.
set(IMGUI_GL3_BACKEND /usr/share/doc/libimgui-dev/examples/backends/imgui_impl_opengl3.cpp)
add_library(apathy_imgui_gl3 OBJECT ${IMGUI_GL3_BACKEND})
target_compile_definitions(apathy_imgui_gl3 PRIVATE IMGUI_IMPL_OPENGL_LOADER_CUSTOM GL_GLEXT_PROTOTYPES)
target_compile_options(apathy_imgui_gl3 PRIVATE -include GL/gl.h -w)
target_include_directories(apathy_imgui_gl3 PRIVATE /usr/include/imgui /usr/include/imgui/backends)

add_library(apathy_render_gl STATIC
  renderer.cpp mesh_view.cpp image.cpp thumbnails.cpp ui.cpp ui_files.cpp ui_plot.cpp imgui_headless.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/shader_sources.cpp $<TARGET_OBJECTS:apathy_imgui_gl3>)
target_compile_definitions(apathy_render_gl PUBLIC GL_GLEXT_PROTOTYPES)
target_include_directories(apathy_render_gl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} /usr/include/imgui)
target_link_libraries(apathy_render_gl PUBLIC apathy_viewer_logic PkgConfig::IMGUI PkgConfig::STB)

add_library(apathy_headless STATIC headless.cpp offscreen.cpp)
target_link_libraries(apathy_headless PUBLIC apathy_render_gl PkgConfig::OSMESA)

add_executable(apathy-render render_main.cpp)
target_link_libraries(apathy-render PRIVATE apathy_headless CLI11::CLI11)
target_include_directories(apathy-render PRIVATE ${PROJECT_SOURCE_DIR}/cli)  # the programs' exit codes

add_executable(apathy-viewer viewer_main.cpp)
target_link_libraries(apathy-viewer PRIVATE apathy_render_gl glfw OpenGL::GL CLI11::CLI11)
target_include_directories(apathy-viewer PRIVATE ${PROJECT_SOURCE_DIR}/cli)
