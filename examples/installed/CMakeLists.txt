# The installed C++ examples (share/flexmech/examples), built against an installed
# flexmech as a user's own project would be: find_package(flexmech) alone.
#   cmake -S <prefix>/share/flexmech/examples -B build -DCMAKE_PREFIX_PATH=<prefix>
#   cmake --build build && build/motor_slider_crank && build/three_shaft_gearbox
cmake_minimum_required(VERSION 3.20)
project(flexmech_examples LANGUAGES CXX)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
find_package(flexmech REQUIRED)
foreach(example motor_slider_crank three_shaft_gearbox)
  add_executable(${example} ${example}.cpp)
  target_link_libraries(${example} PRIVATE flexmech::flexmech)
endforeach()
