# cdik_generate_type_hashes(<out_var> <idl_root>)
#
# Generates ${CMAKE_CURRENT_BINARY_DIR}/type_hashes.cpp at build time: the ROS 2 type hash (RIHS01) of every
# type under <idl_root>/<pkg>/<msg|srv>/<Name>.idl, implementing cdik/ros_dds/type_hash.hpp. Sets <out_var> in
# the caller's scope to the generated file, for target_sources().
#
# The script is stdlib-only Python 3; it reruns when the script or any IDL file changes. A new IDL file is
# picked up at the next configure (CONFIGURE_DEPENDS re-globs on every build).

function(cdik_generate_type_hashes out_var idl_root)
  find_package(Python3 3.8 REQUIRED COMPONENTS Interpreter)
  # The folder of this file, wherever the function is called from (CMake >= 3.17).
  set(script "${CMAKE_CURRENT_FUNCTION_LIST_DIR}/ros_type_hash.py")
  file(GLOB idl_files CONFIGURE_DEPENDS "${idl_root}/*/*/*.idl")
  if(NOT idl_files)
    message(FATAL_ERROR "cdik_generate_type_hashes: no <pkg>/<msg|srv>/<Name>.idl under ${idl_root}")
  endif()
  set(output "${CMAKE_CURRENT_BINARY_DIR}/type_hashes.cpp")
  add_custom_command(
    OUTPUT "${output}"
    COMMAND "${Python3_EXECUTABLE}" "${script}" "${idl_root}" --output "${output}"
    DEPENDS "${script}" ${idl_files}
    COMMENT "ROS 2 type hashes of ${idl_root}"
    VERBATIM)
  set(${out_var} "${output}" PARENT_SCOPE)
endfunction()
