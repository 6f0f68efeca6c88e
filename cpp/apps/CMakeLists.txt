# dexhand-daemon: the controller on a 1 kHz wall-clock loop over LCM.
find_package(Threads REQUIRED)
add_executable(dexhand_daemon dexhand_daemon.cpp)
set_target_properties(dexhand_daemon PROPERTIES OUTPUT_NAME dexhand-daemon)
target_compile_options(dexhand_daemon PRIVATE ${DEXHAND_WARNINGS})
# dexhand_sim for MANIPULATE's trajectories (sim/object_trajectory, pure Eigen) and
# manipulation_base (sim/grasp_sequence): the daemon samples the one implementation the
# in-process tasks run (a static library: only those objects are linked, not the physics).
target_link_libraries(dexhand_daemon PRIVATE dexhand_io dexhand_sim Threads::Threads)
# Installed with the Python package (dexhand/bin/dexhand-daemon; `dexhand daemon` runs it),
# with an RPATH to the lcm wheel's liblcm next to it in site-packages.
set_target_properties(dexhand_daemon PROPERTIES INSTALL_RPATH "$ORIGIN/../../lib")
install(TARGETS dexhand_daemon RUNTIME DESTINATION dexhand/bin)
# The default configuration travels with the package (dexhand/config/daemon.yaml).
install(FILES "${PROJECT_SOURCE_DIR}/config/daemon.yaml" DESTINATION dexhand/config)

# The bare clock_nanosleep loop scripts/bench_daemon.py runs as the host's baseline.
add_executable(dexhand_loop_baseline loop_baseline.cpp)
set_target_properties(dexhand_loop_baseline PROPERTIES OUTPUT_NAME dexhand-loop-baseline)
target_compile_options(dexhand_loop_baseline PRIVATE ${DEXHAND_WARNINGS})
set_target_properties(dexhand_loop_baseline PROPERTIES INSTALL_RPATH "$ORIGIN/../../lib")
install(TARGETS dexhand_loop_baseline RUNTIME DESTINATION dexhand/bin)

# dexhand-generate-config: writes config/daemon.yaml from the parameter table (not installed;
# test_daemon_config_text checks the committed file against it).
add_executable(dexhand_generate_config generate_daemon_config.cpp)
set_target_properties(dexhand_generate_config PROPERTIES OUTPUT_NAME dexhand-generate-config)
target_compile_options(dexhand_generate_config PRIVATE ${DEXHAND_WARNINGS})
target_link_libraries(dexhand_generate_config PRIVATE dexhand_io)
