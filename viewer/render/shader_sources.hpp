#pragma once
// GLSL sources from shaders/, embedded at build time (see embed_shaders.cmake).
namespace apathy::viewer {
extern const char* const k_mesh_vert;
extern const char* const k_mesh_frag;
extern const char* const k_photo_vert;
extern const char* const k_photo_frag;
}  // namespace apathy::viewer
