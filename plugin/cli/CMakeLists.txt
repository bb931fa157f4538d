# The flexmech command. With MPI found (Debian libopenmpi-dev), `flexmech sweep`
# also runs under mpirun; without it, sweeps use the local cores only.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(MPI COMPONENTS CXX QUIET)
# The subcommands' code as a library of its own, so that the Python module
# (plugin/python) runs the very same code as the command (same numbers, same files).
add_library(flexmech_commands STATIC Commands.cpp AnalysisCommands.cpp Sweep.cpp Visualize.cpp)
target_include_directories(flexmech_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(flexmech_commands PUBLIC flexmech_scene nlohmann_json::nlohmann_json)
target_compile_options(flexmech_commands PRIVATE -Wall -Wextra)
set_target_properties(flexmech_commands PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_executable(flexmech_cli flexmech_main.cpp)
# run --visualize: where Debian's libsimbody-dev put Simbody's visualizer program.
find_program(FLEXMECH_SIMBODY_VISUALIZER NAMES simbody-visualizer simbody-visualizer_d
             PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/simbody/libexec /usr/libexec/simbody NO_DEFAULT_PATH)
if(FLEXMECH_SIMBODY_VISUALIZER)
  get_filename_component(visualizer_dir "${FLEXMECH_SIMBODY_VISUALIZER}" DIRECTORY)
  target_compile_definitions(flexmech_commands PRIVATE FLEXMECH_SIMBODY_VISUALIZER_DIR="${visualizer_dir}")
endif()
set_target_properties(flexmech_cli PROPERTIES OUTPUT_NAME flexmech)
target_link_libraries(flexmech_cli PRIVATE flexmech_commands CLI11::CLI11)
target_compile_options(flexmech_cli PRIVATE -Wall -Wextra)
if(MPI_CXX_FOUND)
  target_sources(flexmech_cli PRIVATE MpiWorkQueue.cpp)
  target_link_libraries(flexmech_cli PRIVATE MPI::MPI_CXX)
  target_compile_definitions(flexmech_cli PRIVATE FLEXMECH_WITH_MPI)
endif()
install(TARGETS flexmech_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
