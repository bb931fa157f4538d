# A separate project that uses an installed flexmech exactly as a user would: it asks
# for flexmech alone (Eigen, Simbody and toml11 come through flexmech's config) and is
# built in Release, where NDEBUG must stay defined.
cmake_minimum_required(VERSION 3.20)
project(flexmech_consumer LANGUAGES CXX)
find_package(flexmech REQUIRED)
# This project never asks for toml11 (nor Eigen, nor Simbody): their targets exist here
# only because flexmech's config found them for it.
foreach(target toml11::toml11 Eigen3::Eigen SimTKsimbody)
  if(NOT TARGET ${target})
    message(FATAL_ERROR "flexmech's config did not provide ${target}, which its exported targets need")
  endif()
endforeach()
if(NOT toml11_DIR)
  message(FATAL_ERROR "toml11's CMake package was not found through flexmech's config")
endif()
message(STATUS "toml11 found through flexmech's config at ${toml11_DIR}")
foreach(target flexmech::element flexmech::flexmech flexmech::scene)
  get_target_property(options ${target} INTERFACE_COMPILE_OPTIONS)
  get_target_property(definitions ${target} INTERFACE_COMPILE_DEFINITIONS)
  if(options OR definitions)
    message(FATAL_ERROR "${target} imposes compile options on its users: ${options} ${definitions}")
  endif()
endforeach()

# The element layer alone: no Simbody on its include path or link line.
add_executable(app main.cpp)
target_link_libraries(app PRIVATE flexmech::element)
target_compile_definitions(app PRIVATE $<$<CONFIG:Release>:FLEXMECH_CONSUMER_RELEASE>)

# A Simbody machine and a scene file, Simbody's headers seen only through flexmech's.
add_executable(machine machine.cpp)
target_compile_definitions(machine PRIVATE $<$<CONFIG:Release>:FLEXMECH_CONSUMER_RELEASE>)
target_link_libraries(machine PRIVATE flexmech::flexmech flexmech::scene)
