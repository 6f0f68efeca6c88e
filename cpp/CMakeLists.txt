# The dexhand C++ library. Sources are listed by folder (one concept per file,
# DESIGN.md); the dependency order spatial <- model <- grasp <- control <- rt/io
# is kept by what each file includes.
file(GLOB_RECURSE DEXHAND_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
# src/io is the LCM bridge: its own library (dexhand_io), so nothing below io/ links LCM.
list(FILTER DEXHAND_SOURCES EXCLUDE REGEX "/src/io/")

# cddlib (Debian libcdd-dev), GMP rational build only: exact vertex enumeration and LPs
# for slip/ (seed 000's twist cones), envelop/ and multi_object/ (seeds 001, 002). libcdd (double) is not linked: it
# exports the same dd_* names.
find_path(CDDLIB_INCLUDE_DIR cddlib/cdd.h REQUIRED)
find_library(CDDLIB_GMP_LIBRARY NAMES cddgmp REQUIRED)
find_library(GMP_LIBRARY NAMES gmp REQUIRED)
find_library(GMPXX_LIBRARY NAMES gmpxx REQUIRED)

add_library(dexhand STATIC ${DEXHAND_SOURCES})
add_library(dexhand::dexhand ALIAS dexhand)
target_include_directories(dexhand PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_compile_options(dexhand PRIVATE ${DEXHAND_WARNINGS})
target_link_libraries(dexhand PUBLIC Eigen3::Eigen orocos-kdl yaml-cpp
                      PRIVATE urdfdom::urdfdom_model osqp::osqpstatic Qhull::qhull_r
                      ${CDDLIB_GMP_LIBRARY} ${GMPXX_LIBRARY} ${GMP_LIBRARY})
target_include_directories(dexhand SYSTEM PRIVATE "${CDDLIB_INCLUDE_DIR}")
# The bundled urdf/ is found at run time (model/data_dir.hpp), not baked in here.
target_link_libraries(dexhand PRIVATE ${CMAKE_DL_LIBS})

# The LCM bridge and the daemon's configuration (the only code that includes LCM).
file(GLOB DEXHAND_IO_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/io/*.cpp")
add_library(dexhand_io STATIC ${DEXHAND_IO_SOURCES})
add_library(dexhand::io ALIAS dexhand_io)
target_compile_options(dexhand_io PRIVATE ${DEXHAND_WARNINGS})
target_link_libraries(dexhand_io PUBLIC dexhand PRIVATE dexhand_lcm_types lcm yaml-cpp)

add_subdirectory(apps)
