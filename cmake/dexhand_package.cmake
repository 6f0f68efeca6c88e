# The C++ package other projects use: `cmake --install build --component dev --prefix P`
# puts the library, its public headers, the bundled model files and the CMake package
# files under P, and then in another project
#     find_package(dexhand 0.1 REQUIRED)   # with P on CMAKE_PREFIX_PATH
#     target_link_libraries(app PRIVATE dexhand::dexhand)
# works (tests/consumer/ is such a project; ctest's package_consumer builds it).
#
# Layout under P: lib/libdexhand.a, include/dexhand/..., lib/cmake/dexhand/,
# share/dexhand/urdf/ (the hand, its tendon routing, objects/), share/dexhand/config/.
# Not in it: the LCM bridge (io/) and the simulator (sim/), which are the daemon's and
# the Python package's; the wheel's files are the `python` component (pyproject.toml).
#
# libdexhand is static, so its private dependencies come along as link-only: OSQP (built
# by scripts/bootstrap or cmake/osqp_from_sdist.cmake, not a system package) is copied
# into P/lib/dexhand/osqp/ unless it was found outside this build; dexhandConfig.cmake
# finds it there, and the Debian ones (Eigen, KDL, urdfdom, yaml-cpp, qhull) where they are.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(DEXHAND_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/dexhand")
set(DEXHAND_INSTALL_DATADIR "${CMAKE_INSTALL_DATADIR}/dexhand")

target_include_directories(dexhand PUBLIC "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
set_target_properties(dexhand_cddgmp PROPERTIES EXPORT_NAME cddgmp)

install(TARGETS dexhand dexhand_cddgmp EXPORT dexhandTargets
        ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}" COMPONENT dev
        LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}" COMPONENT dev
        INCLUDES DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
install(DIRECTORY "${PROJECT_SOURCE_DIR}/cpp/include/dexhand"
        DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}" COMPONENT dev
        FILES_MATCHING PATTERN "*.hpp"
        PATTERN "io" EXCLUDE PATTERN "sim" EXCLUDE)
install(DIRECTORY "${PROJECT_SOURCE_DIR}/urdf/" DESTINATION "${DEXHAND_INSTALL_DATADIR}/urdf"
        COMPONENT dev FILES_MATCHING PATTERN "*.urdf" PATTERN "*.yaml" PATTERN "*.md")
install(FILES "${PROJECT_SOURCE_DIR}/config/daemon.yaml"
        DESTINATION "${DEXHAND_INSTALL_DATADIR}/config" COMPONENT dev)

# OSQP: bundled when it is this build's own (build/deps/osqp), found otherwise.
get_filename_component(_osqp_prefix "${osqp_DIR}/../../.." ABSOLUTE)
get_filename_component(_deps_prefix "${DEXHAND_DEPS_PREFIX}" ABSOLUTE)
set(DEXHAND_BUNDLED_OSQP "")
if(_osqp_prefix STREQUAL _deps_prefix)
  set(DEXHAND_BUNDLED_OSQP "${CMAKE_INSTALL_LIBDIR}/dexhand/osqp")
  install(DIRECTORY "${_osqp_prefix}/include/" DESTINATION "${DEXHAND_BUNDLED_OSQP}/include"
          COMPONENT dev)
  install(DIRECTORY "${_osqp_prefix}/lib/" DESTINATION "${DEXHAND_BUNDLED_OSQP}/lib"
          COMPONENT dev)
endif()

install(EXPORT dexhandTargets NAMESPACE dexhand:: DESTINATION "${DEXHAND_INSTALL_CMAKEDIR}"
        COMPONENT dev)
configure_package_config_file("${PROJECT_SOURCE_DIR}/cmake/dexhandConfig.cmake.in"
  "${PROJECT_BINARY_DIR}/dexhandConfig.cmake" INSTALL_DESTINATION "${DEXHAND_INSTALL_CMAKEDIR}"
  PATH_VARS DEXHAND_INSTALL_DATADIR)
# 0.x: a minor version may change the API, so only the same minor version is compatible.
write_basic_package_version_file("${PROJECT_BINARY_DIR}/dexhandConfigVersion.cmake"
  VERSION "${PROJECT_VERSION}" COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/dexhandConfig.cmake"
        "${PROJECT_BINARY_DIR}/dexhandConfigVersion.cmake"
        DESTINATION "${DEXHAND_INSTALL_CMAKEDIR}" COMPONENT dev)
