# apathy::data: the cohorts apathy trains on out of the box, and the ICT-FaceKit importer.
find_package(nlohmann_json 3 REQUIRED)
find_package(ZLIB REQUIRED)
apathy_layer(data
  src/cohort.cpp
  src/cohort_expressions.cpp
  src/cohort_face.cpp
  src/cohort_landmarks.cpp
  src/face_asset.cpp
  src/face_kit.cpp
  src/ict_import.cpp
  src/scan_difficulty.cpp)
target_link_libraries(apathy_data PUBLIC apathy_io apathy_model
  PRIVATE ZLIB::ZLIB $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)

# The default emotion recipe of `apathy import ict`, built in so it needs no install path.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/assets/recipes/ict-bu3dfe.json)
file(READ ${PROJECT_SOURCE_DIR}/assets/recipes/ict-bu3dfe.json APATHY_DEFAULT_RECIPE)
configure_file(src/default_recipe.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/default_recipe.cpp @ONLY)
target_sources(apathy_data PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/default_recipe.cpp)
# The built-in face (assets/ict/face.npz, a compact ICT-FaceKit derivative), embedded with .incbin;
# OBJECT_DEPENDS rebuilds the embedding when the asset changes (the assembler's include is not a
# header the compiler's dependency scan sees).
set(APATHY_FACE_ASSET ${PROJECT_SOURCE_DIR}/assets/ict/face.npz)
if(NOT EXISTS ${APATHY_FACE_ASSET})
  message(FATAL_ERROR "assets/ict/face.npz is missing (scripts/make-face-asset.sh rebuilds it from an ICT-FaceKit checkout)")
endif()
configure_file(src/face_asset_data.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/face_asset_data.cpp @ONLY)
set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/face_asset_data.cpp PROPERTIES OBJECT_DEPENDS ${APATHY_FACE_ASSET})
target_sources(apathy_data PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/face_asset_data.cpp)
