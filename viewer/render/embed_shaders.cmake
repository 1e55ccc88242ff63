# Writes a C++ source holding each shader as a string, so the binary never reads shaders/ at run
# time. Called as: cmake -DOUTPUT=... -DSHADERS="a.vert|b.frag" -P embed_shaders.cmake
set(content "// Generated from shaders/ by viewer/embed_shaders.cmake; do not edit.\n#include \"shader_sources.hpp\"\n\nnamespace apathy::viewer {\n")
string(REPLACE "|" ";" SHADERS "${SHADERS}")
foreach(shader ${SHADERS})
  get_filename_component(name ${shader} NAME)
  string(MAKE_C_IDENTIFIER ${name} identifier)
  file(READ ${shader} text)
  string(APPEND content "const char* const k_${identifier} = R\"APATHY_GLSL(${text})APATHY_GLSL\";\n")
endforeach()
string(APPEND content "}  // namespace apathy::viewer\n")
file(WRITE ${OUTPUT}.tmp "${content}")
file(RENAME ${OUTPUT}.tmp ${OUTPUT})
