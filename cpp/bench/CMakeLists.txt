# Google Benchmark programs (not run by ctest; see README "Benchmarks").
find_package(benchmark REQUIRED)
file(GLOB DEXHAND_BENCH_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp")
foreach(src ${DEXHAND_BENCH_SOURCES})
  get_filename_component(name "${src}" NAME_WE)
  add_executable(${name} "${src}")
  target_link_libraries(${name} PRIVATE dexhand::dexhand benchmark::benchmark)
  if(name MATCHES "simulated_hand")
    target_link_libraries(${name} PRIVATE dexhand::sim)
  endif()
  target_compile_options(${name} PRIVATE ${DEXHAND_WARNINGS})
  # Benchmarks may drive the controller with the tests' rigid hand-object model.
  target_include_directories(${name} PRIVATE "${PROJECT_SOURCE_DIR}/tests/cpp")
endforeach()
