# The dexhand C++ library. Sources are listed by folder (one concept per file,
# DESIGN.md); the dependency order spatial <- model <- grasp <- control <- rt/io
# is kept by what each file includes.
file(GLOB_RECURSE DEXHAND_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
# src/io is the LCM bridge: its own library (dexhand_io), so nothing below io/ links LCM.
list(FILTER DEXHAND_SOURCES EXCLUDE REGEX "/src/io/")
# src/sim is the simulated plant: its own library (dexhand_sim), not the controller's.
list(FILTER DEXHAND_SOURCES EXCLUDE REGEX "/src/sim/")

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

# The simulator: plant models (actuators, tendon friction, sensors, contact summary), the
# recorder and the physics backend (pybullet's C API through the plugin below).
file(GLOB DEXHAND_SIM_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/sim/*.cpp")
add_library(dexhand_sim STATIC ${DEXHAND_SIM_SOURCES})
add_library(dexhand::sim ALIAS dexhand_sim)
target_compile_options(dexhand_sim PRIVATE ${DEXHAND_WARNINGS})
target_include_directories(dexhand_sim SYSTEM PRIVATE "${DEXHAND_PYBULLET_INCLUDE}")
target_include_directories(dexhand_sim PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src/sim")
# dexhand_io for the hand's LCM host (sim/lcm_hand_host: the udpm receiver and sender, the codec).
target_link_libraries(dexhand_sim PUBLIC dexhand PRIVATE dexhand_io ${CMAKE_DL_LIBS})
target_compile_definitions(dexhand_sim PRIVATE DEXHAND_PYBULLET_VERSION="${DEXHAND_PYBULLET_VERSION}")

# The simulator's pybullet plugin (loaded by pybullet's loadPlugin, see its source): a
# module of its own, installed beside dexhand._core. The _wrong_version build returns
# another magic number, for the test that pybullet and dexhand refuse it by name.
function(dexhand_pybullet_plugin name)
  add_library(${name} MODULE "${CMAKE_CURRENT_SOURCE_DIR}/src/sim/pybullet_plugin/dexhand_pybullet_plugin.cpp")
  target_include_directories(${name} SYSTEM PRIVATE "${DEXHAND_PYBULLET_INCLUDE}")
  target_compile_options(${name} PRIVATE ${DEXHAND_WARNINGS})
  set_target_properties(${name} PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden)
endfunction()
dexhand_pybullet_plugin(dexhand_pybullet_plugin)
install(TARGETS dexhand_pybullet_plugin LIBRARY DESTINATION dexhand)
if(DEXHAND_BUILD_TESTS)
  dexhand_pybullet_plugin(dexhand_pybullet_plugin_wrong_version)
  target_compile_definitions(dexhand_pybullet_plugin_wrong_version PRIVATE DEXHAND_PLUGIN_MAGIC_NUMBER=201706001)
  install(TARGETS dexhand_pybullet_plugin_wrong_version LIBRARY DESTINATION dexhand/_test_plugins)
endif()

add_subdirectory(apps)
