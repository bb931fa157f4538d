# The flexmech library. The element layer (src/element) is pure Eigen and never
# includes Simbody headers, so it compiles fast and can be tested alone.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

add_library(flexmech
  src/element/Dofs.cpp
  src/element/Material.cpp
  src/element/CrossSection.cpp
  src/element/BeamProperties.cpp
  src/element/ShapeFunctions.cpp
  src/element/TimoshenkoElement.cpp
  src/element/RigidDisk.cpp
  src/element/NodeMass.cpp
  src/element/BeamModel.cpp
  src/element/ModalSolver.cpp
  src/element/ModalBasis.cpp
  src/simbody/ModalCarriers.cpp
  src/simbody/Unbalance.cpp
  src/simbody/LinearCoordinateConstraint.cpp
  src/simbody/ShaftElasticForce.cpp
  src/simbody/FlexibleShaft.cpp
  src/simbody/Bearing.cpp
  src/simbody/GearMesh.cpp
  src/simbody/Drive.cpp
  src/simbody/RotorModel.cpp
  src/simbody/Campbell.cpp
  src/simbody/PaperGearedRotor.cpp
  src/simbody/PowerMeter.cpp
)
add_library(flexmech::flexmech ALIAS flexmech)
# No compile option reaches consumers: the NDEBUG layout problem of Debian's
# Simbody is handled where flexmech includes Simbody's headers
# (include/flexmech/simbody/SimbodyHeaders.h).
target_include_directories(flexmech PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(flexmech PUBLIC Eigen3::Eigen SimTKsimbody SimTKmath SimTKcommon)
target_compile_options(flexmech PRIVATE -Wall -Wextra -Wpedantic)
target_compile_features(flexmech PUBLIC cxx_std_17)
set_target_properties(flexmech PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  POSITION_INDEPENDENT_CODE ON)

configure_file(include/flexmech/Version.h.in
  ${CMAKE_CURRENT_BINARY_DIR}/generated/flexmech/Version.h @ONLY)
target_include_directories(flexmech PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>)

install(TARGETS flexmech EXPORT flexmechTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/flexmech DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.h")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/generated/flexmech/Version.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/flexmech)
install(EXPORT flexmechTargets NAMESPACE flexmech::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flexmech)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/flexmechConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/flexmechConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flexmech)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/flexmechConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/flexmechConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/flexmechConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flexmech)

add_subdirectory(src/scene)
add_subdirectory(src/mechanism)
add_subdirectory(src/run)
add_subdirectory(cli)
