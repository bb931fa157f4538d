# The flexmech libraries: flexmech::element (src/element, pure Eigen), flexmech::flexmech
# (the Simbody parts, mechanism, runner) and flexmech::scene (TOML scenes).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# The element layer: pure Eigen, no Simbody. A target of its own so that the build
# enforces that promise (tests/check_no_simbody.cmake) and users of the finite
# elements alone need no Simbody.
add_library(flexmech_element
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
)
add_library(flexmech::element ALIAS flexmech_element)
target_include_directories(flexmech_element PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(flexmech_element PUBLIC Eigen3::Eigen)
target_compile_options(flexmech_element PRIVATE -Wall -Wextra -Wpedantic)
target_compile_features(flexmech_element PUBLIC cxx_std_17)
set_target_properties(flexmech_element PROPERTIES EXPORT_NAME element
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  POSITION_INDEPENDENT_CODE ON)

# The Simbody parts. No compile option reaches consumers: the NDEBUG layout problem
# of Debian's Simbody is handled where flexmech includes Simbody's headers
# (include/flexmech/SimbodyHeaders.h).
add_library(flexmech
  # bodies: flexible beams (node chains or modal), their carriers, the rigid crank
  src/bodies/BeamDescription.cpp
  src/bodies/FlexibleBeam.cpp
  src/bodies/FlexibleShaft.cpp
  src/bodies/FlexibleRod.cpp
  src/bodies/ModalCarriers.cpp
  src/bodies/NodeLink.cpp
  src/bodies/NodeMobilizer.cpp
  src/bodies/RodCenterline.cpp
  # forces: bearings, gear mesh, drives, elastic and linear forces, energy meters
  src/forces/Bearing.cpp
  src/forces/GearMesh.cpp
  src/forces/Drive.cpp
  src/forces/SpeedProfile.cpp
  src/forces/RotaryLoad.cpp
  src/forces/BeamElasticForce.cpp
  src/forces/Unbalance.cpp
  src/forces/PowerMeter.cpp
  src/forces/EnergyAccount.cpp
  # constraints: the sliding joint and linear coordinate constraints
  src/constraints/SlidingJoint.cpp
  src/constraints/LinearCoordinateConstraint.cpp
  # analyses: linearization, modes, Campbell diagrams
  src/analyses/RotorModel.cpp
  src/analyses/Campbell.cpp
  src/analyses/ConstrainedLinearization.cpp
  src/analyses/CoupledModes.cpp
  src/analyses/UnbalanceResponse.cpp
  src/analyses/StaticAnalysis.cpp
  src/analyses/FrequencyResponse.cpp
  src/analyses/StabilityMap.cpp
  # machines: the quick-return mechanism assembled from the parts (the paper's geared
  # rotor, paper data only, is validation/paper/, library flexmech_paper)
  src/machines/QuickReturnGeometry.cpp
  src/machines/QuickReturnMechanism.cpp
)
add_library(flexmech::flexmech ALIAS flexmech)
target_link_libraries(flexmech PUBLIC flexmech_element SimTKsimbody SimTKmath SimTKcommon)
target_compile_options(flexmech PRIVATE -Wall -Wextra -Wpedantic)
set_target_properties(flexmech PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  POSITION_INDEPENDENT_CODE ON)

configure_file(include/flexmech/Version.h.in
  ${CMAKE_CURRENT_BINARY_DIR}/generated/flexmech/Version.h @ONLY)

add_subdirectory(src/scene)
add_subdirectory(src/run)
add_subdirectory(cli)
# The Python module: on by default when Debian's pybind11-dev is there. Off in the
# sanitizer tree by default (an extension under ASan needs the runtime preloaded
# into python3; its tests are labelled no-sanitize anyway).
# Debian's python3 (with python3-numpy and python3-matplotlib; the tests run it), not
# another python3 that may come first on PATH (pyenv, a venv).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 QUIET COMPONENTS Interpreter Development.Module)
set(pybind11_FOUND OFF)
if(Python3_FOUND)
  set(PYBIND11_FINDPYTHON ON)  # CMake's FindPython (the Python3 found above), not pybind11's legacy search
  find_package(pybind11 CONFIG QUIET)
endif()
if(FLEXMECH_SANITIZE)
  set(python_default OFF)
else()
  set(python_default ${pybind11_FOUND})
endif()
option(FLEXMECH_PYTHON "Build the flexmech Python module (pybind11)" ${python_default})
if(FLEXMECH_PYTHON)
  add_subdirectory(python)
endif()

install(TARGETS flexmech_element flexmech flexmech_scene EXPORT flexmechTargets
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
