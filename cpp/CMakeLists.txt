# The dexhand C++ library. Sources are listed by folder (one concept per file,
# DESIGN.md); the dependency order spatial <- model <- grasp <- control <- rt/io
# is kept by what each file includes.
file(GLOB_RECURSE DEXHAND_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
# src/io is the LCM bridge: its own library (dexhand_io), so nothing below io/ links LCM.
list(FILTER DEXHAND_SOURCES EXCLUDE REGEX "/src/io/")

add_library(dexhand STATIC ${DEXHAND_SOURCES})
add_library(dexhand::dexhand ALIAS dexhand)
target_include_directories(dexhand PUBLIC "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>")
target_compile_options(dexhand PRIVATE ${DEXHAND_WARNINGS})
target_link_libraries(dexhand PUBLIC Eigen3::Eigen orocos-kdl yaml-cpp dexhand_cddgmp
                      PRIVATE urdfdom::urdfdom_model osqp::osqpstatic Qhull::qhull_r)
# The bundled urdf/ is found at run time (model/data_dir.hpp), not baked in here.
target_link_libraries(dexhand PRIVATE ${CMAKE_DL_LIBS})

# The LCM bridge and the daemon's configuration (the only code that includes LCM).
file(GLOB DEXHAND_IO_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/io/*.cpp")
add_library(dexhand_io STATIC ${DEXHAND_IO_SOURCES})
add_library(dexhand::io ALIAS dexhand_io)
target_compile_options(dexhand_io PRIVATE ${DEXHAND_WARNINGS})
target_link_libraries(dexhand_io PUBLIC dexhand PRIVATE dexhand_lcm_types lcm yaml-cpp)
if(DEXHAND_SANITIZE)
  # lcm-cpp (header-only, in LCM's wheel) dispatches a message to its handler through a
  # void* cast to a class that is not the object's dynamic type (LCMHandler's templates),
  # which -fsanitize=vptr reports on every message: that is LCM's code, not ours.
  set_source_files_properties("${CMAKE_CURRENT_SOURCE_DIR}/src/io/lcm_transport.cpp"
                              PROPERTIES COMPILE_OPTIONS "-fno-sanitize=vptr")
endif()

add_subdirectory(apps)
