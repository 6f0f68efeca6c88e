# The C API and plugin headers of the pinned pybullet (examples/SharedMemory of its PyPI
# sdist), which the simulator's plugin and physics backend are compiled against. One recipe
# for both users:
#   - scripts/bootstrap:  cmake -DPYTHON=<python> -DVERSION=<v> -DINCLUDE=<dir> -P cmake/pybullet_headers_from_sdist.cmake
#   - CMakeLists.txt, when INCLUDE lacks them (a `pip install .` where bootstrap never ran):
#     include()d with PYTHON, VERSION and INCLUDE set.
# Only the 9 headers are kept; the 80 MB sdist is deleted. Skipped if INCLUDE holds them
# (SharedMemoryCommands.h, the last added, marks a complete set).
foreach(_v PYTHON VERSION INCLUDE)
  if(NOT ${_v})
    message(FATAL_ERROR "pybullet_headers_from_sdist.cmake: ${_v} is not set")
  endif()
endforeach()

if(NOT EXISTS "${INCLUDE}/SharedMemory/SharedMemoryCommands.h")
  get_filename_component(_pb_work "${INCLUDE}/../../src-pybullet" ABSOLUTE)
  file(MAKE_DIRECTORY "${_pb_work}")
  file(LOCK "${_pb_work}.lock" GUARD PROCESS TIMEOUT 1800)
  if(NOT EXISTS "${INCLUDE}/SharedMemory/SharedMemoryCommands.h")
    message(STATUS "pybullet ${VERSION}: C API headers from its PyPI sdist into ${INCLUDE}")
    set(_tar "${_pb_work}/pybullet-${VERSION}.tar.gz")
    if(NOT EXISTS "${_tar}")
      execute_process(
        COMMAND "${PYTHON}" -m pip download -q --no-deps --no-binary pybullet
                "pybullet==${VERSION}" -d "${_pb_work}"
        RESULT_VARIABLE _rc ERROR_VARIABLE _err)
      if(NOT _rc EQUAL 0)
        message(FATAL_ERROR "pybullet headers: `${PYTHON} -m pip download pybullet==${VERSION}` "
                            "failed (${_rc}); it needs pip and PyPI:\n${_err}")
      endif()
    endif()
    set(_members "")
    foreach(_h PhysicsClientC_API.h SharedMemoryPublic.h PhysicsClientSharedMemory_C_API.h
               PhysicsClientSharedMemory2_C_API.h PhysicsDirectC_API.h
               plugins/b3PluginAPI.h plugins/b3PluginContext.h
               # the command processor a plugin is handed, and the command and status
               # structs it takes (the plugin's magic number is their version gate)
               PhysicsCommandProcessorInterface.h SharedMemoryCommands.h)
      list(APPEND _members "pybullet-${VERSION}/examples/SharedMemory/${_h}")
    endforeach()
    file(REMOVE_RECURSE "${_pb_work}/pybullet-${VERSION}")
    execute_process(COMMAND "${CMAKE_COMMAND}" -E tar xzf "${_tar}" ${_members}
                    WORKING_DIRECTORY "${_pb_work}" RESULT_VARIABLE _rc ERROR_VARIABLE _err)
    if(NOT _rc EQUAL 0)
      message(FATAL_ERROR "pybullet headers: extracting ${_tar} failed (${_rc}):\n${_err}")
    endif()
    file(REMOVE_RECURSE "${INCLUDE}")
    file(MAKE_DIRECTORY "${INCLUDE}")
    file(COPY "${_pb_work}/pybullet-${VERSION}/examples/SharedMemory" DESTINATION "${INCLUDE}")
    file(REMOVE_RECURSE "${_pb_work}/pybullet-${VERSION}" "${_tar}")
  endif()
  file(LOCK "${_pb_work}.lock" RELEASE)
endif()
