# cmake -DLIBRARY=<built element library> -DLINKS=<its INTERFACE_LINK_LIBRARIES> -DNM=<nm> -P check_no_simbody.cmake
# The element layer promises no Simbody. Checked on what was built, not on intent:
# the target's link interface names no Simbody library, the artefact neither defines
# nor needs a SimTK symbol, and (if it is a shared library) it depends on no SimTK
# library.
if(LINKS MATCHES "SimTK|[Ss]imbody")
  message(FATAL_ERROR "flexmech::element links Simbody: ${LINKS}")
endif()
execute_process(COMMAND ${NM} -C ${LIBRARY} OUTPUT_VARIABLE symbols RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "${NM} ${LIBRARY} failed (${rc})")
endif()
string(LENGTH "${symbols}" length)
if(length LESS 1000)
  message(FATAL_ERROR "${NM} listed almost nothing for ${LIBRARY}: not a check")
endif()
string(REGEX MATCHALL "[^\n]*SimTK::[^\n]*" simtk "${symbols}")
if(simtk)
  list(LENGTH simtk count)
  list(GET simtk 0 first)
  message(FATAL_ERROR "${LIBRARY} has ${count} SimTK symbols, e.g. ${first}")
endif()
if(LIBRARY MATCHES "\\.so")
  file(GET_RUNTIME_DEPENDENCIES LIBRARIES ${LIBRARY} RESOLVED_DEPENDENCIES_VAR deps
       UNRESOLVED_DEPENDENCIES_VAR missing)
  foreach(dep IN LISTS deps missing)
    if(dep MATCHES "SimTK")
      message(FATAL_ERROR "${LIBRARY} depends on ${dep}")
    endif()
  endforeach()
endif()
message(STATUS "${LIBRARY}: no Simbody (${length} bytes of symbols checked)")
