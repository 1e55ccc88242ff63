# apathy::photo: faces found in photographs, the model fitted to their landmarks, the photo on the
# fitted face and edited to a new expression. The only layer that uses dlib.
find_package(nlohmann_json 3 REQUIRED)
apathy_layer(photo
  src/face_detection.cpp
  src/landmark_fit.cpp
  src/detector_offsets.cpp
  src/landmark_overlay.cpp
  src/photo_camera.cpp
  src/photo_texture.cpp
  src/photo_view.cpp
  src/photo_fill.cpp
  src/photo_blend.cpp
  src/photo_edit.cpp
  src/photo_occluders.cpp
  src/photo_glasses.cpp)
target_link_libraries(apathy_photo PUBLIC apathy_io apathy_model PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)

# Face and landmark detection in photos (apathy fit-landmarks --image, the viewer's photo fit).
option(APATHY_WITH_DLIB "Detect faces and landmarks in photos with dlib, when it is installed" ON)
# The 68-point shape predictor: Debian's libdlib-data by default; the environment variable
# APATHY_DLIB_PREDICTOR overrides it at run time.
set(APATHY_DLIB_PREDICTOR /usr/share/dlib/shape_predictor_68_face_landmarks.dat CACHE FILEPATH
    "dlib's shape_predictor_68_face_landmarks.dat (the default; APATHY_DLIB_PREDICTOR in the environment overrides it)")
set(APATHY_HAVE_DLIB OFF CACHE INTERNAL "apathy::photo links dlib (the installed config finds it)")
if(APATHY_WITH_DLIB)
  find_package(dlib CONFIG QUIET)
  if(dlib_FOUND AND EXISTS ${APATHY_DLIB_PREDICTOR})
    target_link_libraries(apathy_photo PRIVATE dlib::dlib)
    target_compile_definitions(apathy_photo PRIVATE APATHY_HAVE_DLIB APATHY_DEFAULT_PREDICTOR="${APATHY_DLIB_PREDICTOR}")
    set(APATHY_HAVE_DLIB ON CACHE INTERNAL "apathy::photo links dlib (the installed config finds it)")
    message(STATUS "apathy: face detection with dlib ${dlib_VERSION}")
  else()
    message(STATUS "apathy: no dlib, or no shape predictor at ${APATHY_DLIB_PREDICTOR} (libdlib-dev, libdlib-data): --image says so")
  endif()
endif()
