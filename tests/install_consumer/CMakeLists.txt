# A separate project that uses an installed flexmech exactly as a user would: it asks
# for flexmech alone (Eigen, Simbody and toml11 come through flexmech's config) and is
# built in Release, where NDEBUG must stay defined.
cmake_minimum_required(VERSION 3.20)
project(flexmech_consumer LANGUAGES CXX)
find_package(flexmech REQUIRED)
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
