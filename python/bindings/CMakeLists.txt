# The private compiled module dexhand._core: thin glue, one bind_<folder>.cpp per
# C++ folder, aggregated by module.cpp. bind_sim.cpp binds the simulator (dexhand_sim).
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG REQUIRED)
file(GLOB DEXHAND_BINDING_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
pybind11_add_module(_core MODULE ${DEXHAND_BINDING_SOURCES})
target_link_libraries(_core PRIVATE dexhand::dexhand dexhand::sim)
target_compile_definitions(_core PRIVATE DEXHAND_VERSION="${PROJECT_VERSION}")
install(TARGETS _core LIBRARY DESTINATION dexhand)
