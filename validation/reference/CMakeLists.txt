# flexmech_reference: the paper's own formulation of the coupled geared rotor and
# quick-return mechanism (issue 6), solved its own way (partitioned DAE, fixed-step
# RK4). Shares only the element layer with the plugin: no Simbody API is used.
add_library(flexmech_reference STATIC src/ReferenceModel.cpp)
target_include_directories(flexmech_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flexmech_reference PUBLIC flexmech Eigen3::Eigen)
target_compile_options(flexmech_reference PRIVATE -Wall -Wextra)

# Scene files mapped onto the reference's parameters: the scene library reads the
# TOML (no Simbody part is built); the physics stays in flexmech_reference.
add_library(flexmech_reference_scene STATIC src/ReferenceScene.cpp)
target_link_libraries(flexmech_reference_scene PUBLIC flexmech_reference flexmech_scene)
target_compile_options(flexmech_reference_scene PRIVATE -Wall -Wextra)

if(FLEXMECH_BUILD_VALIDATION)
  find_package(nlohmann_json 3 REQUIRED)
  add_executable(reference_run reference_run.cpp)
  target_link_libraries(reference_run PRIVATE flexmech_reference nlohmann_json::nlohmann_json)
  target_compile_options(reference_run PRIVATE -Wall -Wextra)
endif()
