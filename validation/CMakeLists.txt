# Analytic references (independent of the plugin: used to check it) and the
# validation programs that write the studies and reports.
add_subdirectory(analytic)

# Cases shared by the validation programs and the tests (header only).
add_library(flexmech_validation_support INTERFACE)
target_include_directories(flexmech_validation_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(flexmech_validation_support INTERFACE flexmech flexmech_analytic)

# The paper's machine (its data, assembled from flexmech parts): the geared rotor and
# the quick-return mechanism's rod and geometry. Not part of the installed library;
# used by the tests, the examples that reproduce the paper and the studies.
add_library(flexmech_paper STATIC paper/PaperGearedRotor.cpp paper/PaperQuickReturn.cpp)
target_include_directories(flexmech_paper PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(flexmech_paper PUBLIC flexmech)
target_compile_options(flexmech_paper PRIVATE -Wall -Wextra -Wpedantic)

if(FLEXMECH_BUILD_VALIDATION)
  foreach(program element_convergence mass_representation)
    add_executable(${program} ${program}.cpp)
    target_link_libraries(${program} PRIVATE flexmech_validation_support)
    target_compile_options(${program} PRIVATE -Wall -Wextra)
  endforeach()
endif()

# Speed is measured in benchmarks, not in timed unit tests.
find_package(benchmark QUIET)
if(FLEXMECH_BUILD_VALIDATION AND benchmark_FOUND)
  add_executable(bench_element bench/bench_element.cpp)
  target_link_libraries(bench_element PRIVATE flexmech benchmark::benchmark)
endif()
if(FLEXMECH_BUILD_VALIDATION)
  # Timing harness for the node mobilizer options (FlexibleShaft.h cites its numbers).
  add_executable(bench_node_mobilizers bench/bench_node_mobilizers.cpp)
  target_link_libraries(bench_node_mobilizers PRIVATE flexmech)
endif()
add_subdirectory(reference)
if(FLEXMECH_BUILD_VALIDATION)
  # Tip v of the quick-return rod for 2..16 elements, uncoupled and coupled
  # (validation/reports/mechanism_convergence/).
  find_package(nlohmann_json 3 REQUIRED)
  add_executable(mechanism_convergence mechanism_convergence.cpp)
  target_link_libraries(mechanism_convergence PRIVATE flexmech_validation_support flexmech_scene
                        nlohmann_json::nlohmann_json)
  target_compile_options(mechanism_convergence PRIVATE -Wall -Wextra)
  # Coupled modes against the rod alone and the rotor alone (validation/reports/coupled_modes/).
  add_executable(coupled_modes coupled_modes.cpp)
  target_link_libraries(coupled_modes PRIVATE flexmech_scene nlohmann_json::nlohmann_json)
  target_compile_options(coupled_modes PRIVATE -Wall -Wextra)
endif()
if(FLEXMECH_BUILD_VALIDATION)
  # Simbody model against the reference formulation (compare_models, issue 6).
  add_subdirectory(compare)
endif()
# Issue 8: speed/accuracy trade and stability at the extremes
# (validation/work_precision/, validation/stability/, reports under validation/reports/).
if(FLEXMECH_BUILD_VALIDATION)
  # Highest retained natural frequency of the rod and shaft meshes (element layer only).
  add_executable(stiff_modes work_precision/stiff_modes.cpp)
  target_link_libraries(stiff_modes PRIVATE flexmech)
  target_compile_options(stiff_modes PRIVATE -Wall -Wextra)
endif()
if(FLEXMECH_BUILD_VALIDATION AND benchmark_FOUND)
  # Cost of one evaluation and one step against element count (fit: work_precision/fit_bench.py).
  add_executable(bench_step bench/bench_step.cpp)
  target_link_libraries(bench_step PRIVATE flexmech_paper flexmech_scene benchmark::benchmark)
  target_compile_definitions(bench_step PRIVATE FLEXMECH_EXAMPLE_SCENES_DIR="${PROJECT_SOURCE_DIR}/examples/scenes")
endif()
