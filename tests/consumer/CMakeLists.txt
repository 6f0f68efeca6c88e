# A project outside dexhand that uses the installed C++ package: find_package(dexhand)
# from an install prefix (CMAKE_PREFIX_PATH), link dexhand::dexhand, nothing else.
# Built and run by ctest's package_consumer (run_consumer.cmake), which installs the
# `dev` component into a temporary prefix first.
cmake_minimum_required(VERSION 3.20)
project(dexhand_consumer LANGUAGES CXX)

find_package(dexhand 0.1 REQUIRED)

add_executable(grasp_check grasp_check.cpp)
target_compile_features(grasp_check PRIVATE cxx_std_17)
target_link_libraries(grasp_check PRIVATE dexhand::dexhand)
install(TARGETS grasp_check RUNTIME DESTINATION bin)
# What the package says its data directory is, for the driver to compare with.
file(WRITE "${PROJECT_BINARY_DIR}/dexhand_data_dir.txt" "${dexhand_DATA_DIR}")
