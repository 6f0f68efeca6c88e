# dexhand: one build for the library, the LCM types, the Python module, the tests
# and the benchmarks. scikit-build-core (pyproject.toml) drives it into build/, and
# ctest runs from the same tree (scripts/test).
cmake_minimum_required(VERSION 3.20)
project(dexhand VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DEXHAND_BUILD_TESTS "Build the GoogleTest suites (ctest)" ON)
option(DEXHAND_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(DEXHAND_BUILD_PYTHON "Build the pybind11 module dexhand._core" ON)
option(DEXHAND_SANITIZE "AddressSanitizer + UndefinedBehaviorSanitizer build (scripts/test --sanitize)" OFF)
set(DEXHAND_DEPS_PREFIX "${PROJECT_SOURCE_DIR}/build/deps/osqp" CACHE PATH
    "Where scripts/bootstrap installed OSQP")

# The venv's site-packages holds the lcm wheel (lcmConfig.cmake, liblcm, lcm-gen)
# and pybind11's CMake files.
find_package(Python 3.10 REQUIRED COMPONENTS Interpreter Development.Module)
# Under pip's build isolation they are in the isolated build environment (pyproject.toml's
# build requirements), not in the venv's purelib: ask where the lcm package is.
execute_process(
  COMMAND "${Python_EXECUTABLE}" -c
    "import importlib.util as u, os, sysconfig; s = u.find_spec('lcm'); print(os.path.dirname(os.path.dirname(s.origin)) if s else sysconfig.get_paths()['purelib'])"
  OUTPUT_VARIABLE DEXHAND_SITE_PACKAGES OUTPUT_STRIP_TRAILING_WHITESPACE)
list(APPEND CMAKE_PREFIX_PATH "${DEXHAND_DEPS_PREFIX}" "${DEXHAND_SITE_PACKAGES}"
     "${DEXHAND_SITE_PACKAGES}/lib/lcm/cmake" "${DEXHAND_SITE_PACKAGES}/pybind11/share/cmake")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(orocos_kdl REQUIRED)
find_package(urdfdom REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(osqp QUIET)
if(NOT osqp_FOUND)
  # Where scripts/bootstrap never ran (a plain `pip install .`): build it the same way.
  set(PYTHON "${Python_EXECUTABLE}")
  set(PREFIX "${DEXHAND_DEPS_PREFIX}")
  include(cmake/osqp_from_sdist.cmake)
  find_package(osqp REQUIRED PATHS "${DEXHAND_DEPS_PREFIX}" NO_DEFAULT_PATH)
endif()
find_package(Qhull REQUIRED)
# cddlib (Debian libcdd-dev) in its GMP-rational build: exact LPs (grasp/exact_lp.hpp) and
# exact vertex enumeration (slip/ twist cones, envelop/, multi_object/).
# Only libcddgmp: libcdd exports the same dd_* names in floating point.
find_path(CDDLIB_INCLUDE_DIR cddlib/cdd.h REQUIRED)
find_library(CDDLIB_GMP_LIBRARY cddgmp REQUIRED)
find_library(GMP_LIBRARY gmp REQUIRED)
find_library(GMPXX_LIBRARY gmpxx REQUIRED)
find_path(GMPXX_INCLUDE_DIR gmpxx.h REQUIRED)
add_library(dexhand_cddgmp INTERFACE)
target_include_directories(dexhand_cddgmp SYSTEM INTERFACE "${CDDLIB_INCLUDE_DIR}" "${GMPXX_INCLUDE_DIR}")
target_link_libraries(dexhand_cddgmp INTERFACE "${CDDLIB_GMP_LIBRARY}" "${GMPXX_LIBRARY}" "${GMP_LIBRARY}")
find_package(lcm REQUIRED)
# pybullet's C API and plugin headers, of exactly the pinned pybullet (scripts/requirements.txt),
# from its PyPI sdist (cmake/pybullet_headers_from_sdist.cmake): the simulator's plugin and physics backend
# (cpp/src/sim) are compiled against them.
file(STRINGS "${PROJECT_SOURCE_DIR}/scripts/requirements.txt" DEXHAND_PYBULLET_PIN REGEX "^pybullet==")
string(REGEX REPLACE "^pybullet==([^ ]+).*" "\\1" DEXHAND_PYBULLET_VERSION "${DEXHAND_PYBULLET_PIN}")
set(DEXHAND_PYBULLET_INCLUDE "${PROJECT_SOURCE_DIR}/build/deps/pybullet-${DEXHAND_PYBULLET_VERSION}/include"
    CACHE PATH "pybullet's C API headers (examples/SharedMemory of its sdist, scripts/bootstrap)")
if(NOT EXISTS "${DEXHAND_PYBULLET_INCLUDE}/SharedMemory/SharedMemoryCommands.h")
  # Where scripts/bootstrap never ran (a plain `pip install .`): fetch them the same way.
  set(PYTHON "${Python_EXECUTABLE}")
  set(VERSION "${DEXHAND_PYBULLET_VERSION}")
  set(INCLUDE "${DEXHAND_PYBULLET_INCLUDE}")
  include(cmake/pybullet_headers_from_sdist.cmake)
endif()
# Checked at build time against the installed module: the headers' magic number is the API
# version pybullet reports (a mismatch is refused again at run time, by name).
file(STRINGS "${DEXHAND_PYBULLET_INCLUDE}/SharedMemory/SharedMemoryPublic.h" DEXHAND_PYBULLET_MAGIC_LINE
     REGEX "^#define SHARED_MEMORY_MAGIC_NUMBER ")
string(REGEX REPLACE ".* ([0-9]+).*" "\\1" DEXHAND_PYBULLET_MAGIC "${DEXHAND_PYBULLET_MAGIC_LINE}")
execute_process(COMMAND "${Python_EXECUTABLE}" -c "import pybullet; print(pybullet.getAPIVersion())"
                OUTPUT_VARIABLE DEXHAND_PYBULLET_INSTALLED_MAGIC OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET RESULT_VARIABLE DEXHAND_PYBULLET_IMPORT)
if(DEXHAND_PYBULLET_IMPORT EQUAL 0 AND NOT DEXHAND_PYBULLET_INSTALLED_MAGIC STREQUAL DEXHAND_PYBULLET_MAGIC)
  message(WARNING "the installed pybullet's API version is ${DEXHAND_PYBULLET_INSTALLED_MAGIC}, the "
                  "headers' (pybullet==${DEXHAND_PYBULLET_VERSION}) ${DEXHAND_PYBULLET_MAGIC}: pybullet "
                  "will refuse the simulator's plugin and dexhand.sim will use pybullet's Python API")
endif()
find_package(Java COMPONENTS Development)

# scripts/test --sanitize builds this into build-sanitize/ (C++ library, daemon, ctest; no
# Python module): every report is an error. The allocation counters then read ASan's
# allocation hook instead of replacing malloc (cpp/include/dexhand/rt/allocation_counter.hpp),
# and the one file that includes lcm-cpp is built without -fsanitize=vptr (cpp/CMakeLists.txt).
if(DEXHAND_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

set(DEXHAND_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
    -Wold-style-cast -Wcast-align -Woverloaded-virtual -Wconversion -Wno-sign-conversion)

# install() rules without a COMPONENT are the wheel's (pyproject.toml installs only
# this component); the C++ package for other projects is the `dev` component.
set(CMAKE_INSTALL_DEFAULT_COMPONENT_NAME python)
add_subdirectory(lcm_types)
add_subdirectory(cpp)
include(cmake/dexhand_package.cmake)
if(DEXHAND_BUILD_PYTHON)
  add_subdirectory(python/bindings)
endif()
if(DEXHAND_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests/cpp)
  # The installed C++ package, used by another project (tests/consumer/). Not in the
  # sanitizer build: its libdexhand.a needs the sanitizer runtimes the consumer lacks.
  if(NOT DEXHAND_SANITIZE)
    add_test(NAME package_consumer COMMAND "${CMAKE_COMMAND}" "-DDEXHAND_BINARY_DIR=${PROJECT_BINARY_DIR}"
             "-DCONSUMER_SOURCE_DIR=${PROJECT_SOURCE_DIR}/tests/consumer"
             -P "${PROJECT_SOURCE_DIR}/tests/consumer/run_consumer.cmake")
  endif()
endif()
if(DEXHAND_BUILD_BENCHMARKS)
  add_subdirectory(cpp/bench)
endif()

# The model files travel with the Python package, so dexhand.utah_mit_hand() works
# from any directory.
install(DIRECTORY urdf/ DESTINATION dexhand/urdf FILES_MATCHING
        PATTERN "*.urdf" PATTERN "*.yaml" PATTERN "*.md")
