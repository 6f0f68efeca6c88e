# ctest's package_consumer: install dexhand's `dev` component into a temporary prefix
# outside the source tree, build tests/consumer/ against it with find_package(dexhand),
# and run its grasp_check three ways:
#   1. from the consumer's build tree, no DEXHAND_DATA_DIR: must fail to find the model
#      files (exit 3), i.e. the installed library does not read dexhand's source tree;
#   2. with DEXHAND_DATA_DIR=<dexhand_DATA_DIR>/urdf (what dexhandConfig.cmake says);
#   3. installed into the same prefix (bin/grasp_check): found beside it, no variable.
# Usage: cmake -DDEXHAND_BINARY_DIR=<build> -DCONSUMER_SOURCE_DIR=<tests/consumer>
#              [-DKEEP=ON] -P run_consumer.cmake
foreach(v DEXHAND_BINARY_DIR CONSUMER_SOURCE_DIR)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "run_consumer.cmake: -D${v}=... is required")
  endif()
endforeach()
if(DEFINED ENV{TMPDIR} AND IS_DIRECTORY "$ENV{TMPDIR}")
  set(_tmp "$ENV{TMPDIR}")
else()
  set(_tmp "/tmp")
endif()
# One fixed directory per dexhand build tree: the same paths on every run, so ccache can
# serve the consumer's compile (a random name made it a miss, ~50 s on a loaded machine).
string(SHA1 _tag "${DEXHAND_BINARY_DIR}")
string(SUBSTRING "${_tag}" 0 12 _tag)
set(work "${_tmp}/dexhand_consumer_${_tag}")
set(prefix "${work}/prefix")
file(REMOVE_RECURSE "${work}")

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}\n(work dir kept: ${work})")
  endif()
endfunction()

run("cmake --install (dev component)"
    "${CMAKE_COMMAND}" --install "${DEXHAND_BINARY_DIR}" --component dev --prefix "${prefix}")
foreach(f lib/libdexhand.a lib/cmake/dexhand/dexhandConfig.cmake
          lib/cmake/dexhand/dexhandConfigVersion.cmake include/dexhand/grasp/grasp.hpp
          share/dexhand/urdf/utah_mit_hand.urdf share/dexhand/config/daemon.yaml)
  if(NOT EXISTS "${prefix}/${f}")
    message(FATAL_ERROR "the install lacks ${f} (prefix ${prefix})")
  endif()
endforeach()
# The LCM bridge and the simulator are not part of the C++ package.
foreach(d include/dexhand/io include/dexhand/sim)
  if(EXISTS "${prefix}/${d}")
    message(FATAL_ERROR "the install holds ${d}, which is not part of the package")
  endif()
endforeach()

find_program(_ninja ninja)
set(_gen "")
if(_ninja)
  set(_gen -G Ninja)
endif()
run("configuring the consumer (find_package(dexhand))"
    "${CMAKE_COMMAND}" -S "${CONSUMER_SOURCE_DIR}" -B "${work}/build" ${_gen}
    -DCMAKE_BUILD_TYPE=Release "-DCMAKE_PREFIX_PATH=${prefix}" "-DCMAKE_INSTALL_PREFIX=${prefix}")
run("building the consumer" "${CMAKE_COMMAND}" --build "${work}/build")
file(READ "${work}/build/dexhand_data_dir.txt" data_dir)
if(NOT data_dir STREQUAL "${prefix}/share/dexhand")
  message(FATAL_ERROR "dexhand_DATA_DIR is '${data_dir}', expected '${prefix}/share/dexhand'")
endif()
set(exe "${work}/build/grasp_check")

# 1. Nothing tells the library where the data is, and the program is not installed.
execute_process(COMMAND "${CMAKE_COMMAND}" -E env --unset=DEXHAND_DATA_DIR "${exe}" "${data_dir}/urdf"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 3 OR NOT out MATCHES "were not found")
  message(FATAL_ERROR "without DEXHAND_DATA_DIR the consumer should not find the model "
                      "files (exit 3), got exit ${rc}:\n${out}${err}")
endif()
message(STATUS "1. no DEXHAND_DATA_DIR, not installed: not found, as expected")

# 2. DEXHAND_DATA_DIR as dexhandConfig.cmake documents it.
run("grasp_check with DEXHAND_DATA_DIR"
    "${CMAKE_COMMAND}" -E env "DEXHAND_DATA_DIR=${data_dir}/urdf" "${exe}" "${data_dir}/urdf")
message(STATUS "2. DEXHAND_DATA_DIR=${data_dir}/urdf: all checks passed")

# 3. Installed beside the package: bin/ + share/dexhand/urdf.
run("installing the consumer" "${CMAKE_COMMAND}" --install "${work}/build")
execute_process(COMMAND "${CMAKE_COMMAND}" -E env --unset=DEXHAND_DATA_DIR
                        "${prefix}/bin/grasp_check" "${data_dir}/urdf"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "installed grasp_check failed (${rc}):\n${err}\n(work dir kept: ${work})")
endif()
message(STATUS "3. installed in the prefix, no DEXHAND_DATA_DIR: all checks passed")
if(NOT KEEP)
  file(REMOVE_RECURSE "${work}")
endif()
