# The Simbody model against the reference formulation on one scene (issue 6):
# library (also used by the reduced refinement test) and the compare_models program.
# Validation code: the plugin's flexmech command does not depend on it.
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
add_library(flexmech_model_comparison STATIC ModelComparison.cpp)
target_include_directories(flexmech_model_comparison PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(flexmech_model_comparison PUBLIC flexmech_reference_scene flexmech_scene nlohmann_json::nlohmann_json)
target_compile_options(flexmech_model_comparison PRIVATE -Wall -Wextra)

add_executable(compare_models compare_models.cpp)
target_link_libraries(compare_models PRIVATE flexmech_model_comparison CLI11::CLI11)
target_compile_definitions(compare_models PRIVATE
  FLEXMECH_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/examples/flexmech_plot.py")
target_compile_options(compare_models PRIVATE -Wall -Wextra)
