find_package(nlohmann_json 3 REQUIRED)

add_executable(rod_modes rod_modes.cpp)
target_link_libraries(rod_modes PRIVATE flexmech flexmech_analytic nlohmann_json::nlohmann_json)
target_compile_options(rod_modes PRIVATE -Wall -Wextra)
# The paper's geared rotor: first ten natural frequencies at 100 rad/s, Campbell
# diagram and critical speeds (CSV in the directory given on the command line).
add_executable(geared_rotor_modes geared_rotor_modes.cpp)
target_link_libraries(geared_rotor_modes PRIVATE flexmech_paper)
target_compile_options(geared_rotor_modes PRIVATE -Wall -Wextra)

add_executable(quick_return_uncoupled quick_return_uncoupled.cpp)
target_link_libraries(quick_return_uncoupled PRIVATE flexmech_paper)
target_compile_options(quick_return_uncoupled PRIVATE -Wall -Wextra)

# The tutorial (examples/tutorial/README.md): its programs.
add_subdirectory(tutorial)
# Machines of one's own from flexmech parts and plain Simbody ones (issue 16), each a
# TimeStepper run with an asserted energy balance and its modes. Installed with a
# CMakeLists.txt of their own, and built against the installed package by the test
# InstalledExamples.BuildAgainstThePrefixAndRun.
foreach(example motor_slider_crank three_shaft_gearbox)
  add_executable(${example} ${example}.cpp)
  target_link_libraries(${example} PRIVATE flexmech)
  target_compile_options(${example} PRIVATE -Wall -Wextra)
endforeach()
include(GNUInstallDirs)
install(FILES motor_slider_crank.cpp three_shaft_gearbox.cpp installed/CMakeLists.txt
        DESTINATION ${CMAKE_INSTALL_DATADIR}/flexmech/examples)
