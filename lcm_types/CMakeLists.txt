# LCM message types (package dexhand_lcm). lcm-gen runs at build time for C++,
# Python and Java; nothing generated is committed. Types are listed by hand so
# that adding one is a reviewed change.
set(DEXHAND_LCM_TYPES
  hand_state_t object_state_t hand_command_t task_command_t
  contact_status_t grasp_status_t slip_event_t controller_stats_t constraint_state_t
  predicted_constraint_state_t)

set(_gen "${CMAKE_CURRENT_BINARY_DIR}/gen")
set(_lcm_files "")
set(_cpp_headers "")
set(_py_files "${_gen}/python/dexhand_lcm/__init__.py")
set(_java_files "")
foreach(t ${DEXHAND_LCM_TYPES})
  list(APPEND _lcm_files "${CMAKE_CURRENT_SOURCE_DIR}/dexhand_lcm/${t}.lcm")
  list(APPEND _cpp_headers "${_gen}/cpp/dexhand_lcm/${t}.hpp")
  list(APPEND _py_files "${_gen}/python/dexhand_lcm/${t}.py")
  list(APPEND _java_files "${_gen}/java/dexhand_lcm/${t}.java")
endforeach()

add_custom_command(
  OUTPUT ${_cpp_headers} ${_py_files} ${_java_files}
  COMMAND ${CMAKE_COMMAND} -E make_directory "${_gen}/cpp" "${_gen}/python" "${_gen}/java"
  COMMAND lcm-gen --cpp --cpp-hpath "${_gen}/cpp" --cpp-std=c++11 ${_lcm_files}
  COMMAND lcm-gen --python --ppath "${_gen}/python" ${_lcm_files}
  COMMAND lcm-gen --java --jpath "${_gen}/java" ${_lcm_files}
  DEPENDS ${_lcm_files}
  COMMENT "lcm-gen: dexhand_lcm types for C++, Python and Java"
  VERBATIM)
add_custom_target(dexhand_lcm_gen ALL DEPENDS ${_cpp_headers} ${_py_files} ${_java_files})

# C++: header-only types, linked with the shared liblcm of the wheel.
add_library(dexhand_lcm_types INTERFACE)
add_dependencies(dexhand_lcm_types dexhand_lcm_gen)
# SYSTEM: lcm-gen's code (a string field's size_t -> int) is not held to our warnings.
target_include_directories(dexhand_lcm_types SYSTEM INTERFACE "${_gen}/cpp")
target_link_libraries(dexhand_lcm_types INTERFACE lcm)

# Python: the generated package dexhand_lcm goes next to dexhand in the wheel.
install(DIRECTORY "${_gen}/python/dexhand_lcm" DESTINATION .)

# Java: a jar of the types for lcm-spy (dexhand spy).
get_target_property(_lcm_jar lcm-java IMPORTED_LOCATION)
if(Java_JAVAC_EXECUTABLE AND Java_JAR_EXECUTABLE AND _lcm_jar)
  set(_jar "${CMAKE_CURRENT_BINARY_DIR}/dexhand_lcm.jar")
  add_custom_command(
    OUTPUT "${_jar}"
    COMMAND ${CMAKE_COMMAND} -E make_directory "${_gen}/classes"
    COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -source 8 -target 8 -cp "${_lcm_jar}"
            -d "${_gen}/classes" ${_java_files}
    COMMAND ${Java_JAR_EXECUTABLE} cf "${_jar}" -C "${_gen}/classes" .
    DEPENDS ${_java_files}
    COMMENT "javac: dexhand_lcm.jar for lcm-spy"
    VERBATIM)
  add_custom_target(dexhand_lcm_jar ALL DEPENDS "${_jar}")
  install(FILES "${_jar}" DESTINATION dexhand/java)
else()
  message(WARNING "No javac/jar found: dexhand_lcm.jar (for lcm-spy) is not built. "
                  "Install default-jdk-headless (scripts/bootstrap does).")
endif()
