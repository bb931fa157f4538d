# cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... -DSCENE=... -P run.cmake
# Installs the build tree into a scratch prefix, then configures, builds and runs
# the consumer project against it with find_package(flexmech).
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix
                RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "cmake --install failed (${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR}/build
                        -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_BUILD_TYPE=Release
                RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "configuring the consumer failed (${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK_DIR}/build RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "building the consumer failed (${rc})")
endif()
foreach(program app machine)
  execute_process(COMMAND ${WORK_DIR}/build/${program} ${SCENE} RESULT_VARIABLE rc)
  if(rc)
    message(FATAL_ERROR "the consumer's ${program} ran but failed (${rc})")
  endif()
endforeach()

# The installed Python module (issue 18), when the build made one: importable from the
# prefix alone, its libraries found relative to it, and able to read and run a scene.
if(PYTHON AND EXISTS ${WORK_DIR}/prefix/lib/python3/dist-packages/flexmech/__init__.py)
  execute_process(COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${WORK_DIR}/prefix/lib/python3/dist-packages
                          ${PYTHON} -c "import flexmech, sys; r = flexmech.load(sys.argv[1], {'run.duration': 0.001}).run(); assert r.status == 'completed', r.failure; print('installed flexmech module:', flexmech.__file__, r.rows, 'rows')" ${SCENE}
                  RESULT_VARIABLE rc)
  if(rc)
    message(FATAL_ERROR "the installed Python module failed (${rc})")
  endif()
endif()
