# `cmake --install` puts the layers, their headers (include/apathy, with the umbrella
# apathy/apathy.hpp) and a package config in the prefix, so that another project can write
#   find_package(apathy REQUIRED)
#   target_link_libraries(app PRIVATE apathy::core)   # or a layer: apathy::model, apathy::io, ...
# examples/embed is such a project; the test suite builds it against an installed tree.
include(CMakePackageConfigHelpers)
set(APATHY_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/apathy)

install(TARGETS apathy_model apathy_io apathy_data apathy_photo apathy_report apathy_core
        EXPORT apathyTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
foreach(layer model io data photo report)
  install(DIRECTORY ${layer}/include/apathy DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
install(FILES include/apathy/apathy.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/apathy)
install(EXPORT apathyTargets NAMESPACE apathy:: DESTINATION ${APATHY_CMAKE_DIR})

configure_package_config_file(apathyConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/apathyConfig.cmake
                              INSTALL_DESTINATION ${APATHY_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/apathyConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/apathyConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/apathyConfigVersion.cmake
        DESTINATION ${APATHY_CMAKE_DIR})
