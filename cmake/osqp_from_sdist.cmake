# OSQP 0.6.3 (C) built from the PyPI sdist osqp==0.6.7.post3 (its osqp_sources/ holds the
# C library; Debian has no OSQP) and installed into a prefix. One recipe for both users:
#   - scripts/bootstrap:  cmake -DPYTHON=<python> -DPREFIX=<prefix> -P cmake/osqp_from_sdist.cmake
#   - CMakeLists.txt, when find_package(osqp) finds nothing (a `pip install .` on a machine
#     where bootstrap never ran): include()d with PYTHON and PREFIX set.
# The sdist comes from PyPI through pip (`pip download --no-binary`, hash-checked), the
# only network access; nothing is copied into the repository. Skipped if PREFIX already
# holds lib/cmake/osqp/osqp-config.cmake.
set(_osqp_sdist_version "0.6.7.post3")
set(_osqp_sdist_sha256 "b0c5e0a721f21c9724097a4fd50108304d296468d124e16f34ac67046f7020e1")
foreach(_v PYTHON PREFIX)
  if(NOT ${_v})
    message(FATAL_ERROR "osqp_from_sdist.cmake: ${_v} is not set")
  endif()
endforeach()

if(NOT EXISTS "${PREFIX}/lib/cmake/osqp/osqp-config.cmake")
  get_filename_component(_osqp_work "${PREFIX}/../src" ABSOLUTE)
  # The sdist's CMake writes its generated header into its own source tree: one build at a
  # time per work directory.
  file(MAKE_DIRECTORY "${_osqp_work}")
  file(LOCK "${_osqp_work}.lock" GUARD PROCESS TIMEOUT 1800)
  if(NOT EXISTS "${PREFIX}/lib/cmake/osqp/osqp-config.cmake")
    message(STATUS "OSQP: building osqp==${_osqp_sdist_version} (PyPI sdist) into ${PREFIX}")
    set(_req "${_osqp_work}/osqp-sdist-requirements.txt")
    file(WRITE "${_req}" "osqp==${_osqp_sdist_version} --hash=sha256:${_osqp_sdist_sha256}\n")
    set(_tar "${_osqp_work}/osqp-${_osqp_sdist_version}.tar.gz")
    if(NOT EXISTS "${_tar}")
      execute_process(
        COMMAND "${PYTHON}" -m pip download -q --no-deps --no-binary osqp --require-hashes
                -r "${_req}" -d "${_osqp_work}"
        RESULT_VARIABLE _rc ERROR_VARIABLE _err)
      if(NOT _rc EQUAL 0)
        message(FATAL_ERROR "OSQP: `${PYTHON} -m pip download osqp==${_osqp_sdist_version}` "
                            "failed (${_rc}); it needs pip and PyPI:\n${_err}")
      endif()
    endif()
    file(SHA256 "${_tar}" _sum)
    if(NOT _sum STREQUAL _osqp_sdist_sha256)
      message(FATAL_ERROR "OSQP: ${_tar} has sha256 ${_sum}, expected ${_osqp_sdist_sha256}")
    endif()
    file(REMOVE_RECURSE "${_osqp_work}/osqp-${_osqp_sdist_version}" "${_osqp_work}/build")
    file(ARCHIVE_EXTRACT INPUT "${_tar}" DESTINATION "${_osqp_work}")
    set(_src "${_osqp_work}/osqp-${_osqp_sdist_version}/osqp_sources")
    # The sdist omits the demo program that its CMakeLists always declares.
    file(WRITE "${_src}/examples/osqp_demo.c" "int main(void) { return 0; }\n")
    find_program(_osqp_ninja ninja)
    set(_gen "")
    if(_osqp_ninja)
      set(_gen -G Ninja)
    endif()
    # No printing and no Ctrl-C handler inside the real-time loop; timing kept for the
    # solve-time report; no MKL Pardiso (it would dlopen at run time).
    foreach(_step configure build install)
      if(_step STREQUAL "configure")
        set(_cmd "${CMAKE_COMMAND}" -S "${_src}" -B "${_osqp_work}/build" ${_gen}
            -DCMAKE_BUILD_TYPE=Release -DCMAKE_POSITION_INDEPENDENT_CODE=ON
            "-DCMAKE_INSTALL_PREFIX=${PREFIX}" -DPRINTING=OFF -DPROFILING=ON -DCTRLC=OFF
            -DDLONG=ON -DENABLE_MKL_PARDISO=OFF -DUNITTESTS=OFF)
      elseif(_step STREQUAL "build")
        set(_cmd "${CMAKE_COMMAND}" --build "${_osqp_work}/build")
      else()
        set(_cmd "${CMAKE_COMMAND}" --install "${_osqp_work}/build")
      endif()
      execute_process(COMMAND ${_cmd} RESULT_VARIABLE _rc OUTPUT_FILE "${_osqp_work}/${_step}.log"
                      ERROR_FILE "${_osqp_work}/${_step}.err.log")
      if(NOT _rc EQUAL 0)
        message(FATAL_ERROR "OSQP ${_step} failed (${_rc}): see ${_osqp_work}/${_step}.log "
                            "and ${_step}.err.log")
      endif()
    endforeach()
    message(STATUS "OSQP: installed into ${PREFIX}")
  endif()
  file(LOCK "${_osqp_work}.lock" RELEASE)
endif()
