cmake_minimum_required(VERSION 3.20)
# cmake -DBUILD_DIR=... -DWORK_DIR=... -P install_examples.cmake
# Installs the build tree into a scratch prefix, then configures and builds the
# installed examples (<prefix>/share/flexmech/examples) as a project of their own
# against that prefix alone, and runs each: every example exits 0 only when its
# energy balance holds within its stated bound and its modes are sane.
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "cmake --install failed (${rc})")
endif()
set(examples ${WORK_DIR}/prefix/share/flexmech/examples)
foreach(file CMakeLists.txt motor_slider_crank.cpp three_shaft_gearbox.cpp)
  if(NOT EXISTS ${examples}/${file})
    message(FATAL_ERROR "the install has no ${examples}/${file}")
  endif()
endforeach()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${examples} -B ${WORK_DIR}/build
                        -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_BUILD_TYPE=Release
                RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "configuring the installed examples failed (${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK_DIR}/build RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "building the installed examples failed (${rc})")
endif()
foreach(program motor_slider_crank three_shaft_gearbox)
  execute_process(COMMAND ${WORK_DIR}/build/${program} RESULT_VARIABLE rc)
  if(rc)
    message(FATAL_ERROR "the installed example ${program} failed (${rc})")
  endif()
endforeach()
