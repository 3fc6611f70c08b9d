# cdik_generate_idl(<out_sources_var> <out_include_dir_var> IDL_ROOT <dir> IDLS <rel paths...>
#                   [INCLUDE_DIRS <more IDL roots the files include from...>])
#
# Runs fastddsgen at build time for each IDL file `<pkg>/<kind>/<Name>.idl` under IDL_ROOT.
# fastddsgen regenerates every included IDL flat into its output folder, so each file is generated
# into a scratch folder of its own and only its own four outputs are copied to
# `<build>/gen/<pkg>/<kind>/`, which matches the generated `#include "pkg/kind/Name.h"` lines.
# Nothing generated lands in the source tree.
find_program(CDIK_FASTDDSGEN fastddsgen REQUIRED)

function(cdik_generate_idl out_sources out_include_dir)
  cmake_parse_arguments(ARG "" "IDL_ROOT" "IDLS;INCLUDE_DIRS" ${ARGN})
  set(include_flags -I "${ARG_IDL_ROOT}")
  foreach(dir IN LISTS ARG_INCLUDE_DIRS)
    list(APPEND include_flags -I "${dir}")
  endforeach()
  set(gen_root "${CMAKE_CURRENT_BINARY_DIR}/gen")
  set(scratch_root "${CMAKE_CURRENT_BINARY_DIR}/idl_scratch")
  set(all_idl_paths "")
  foreach(rel IN LISTS ARG_IDLS)
    list(APPEND all_idl_paths "${ARG_IDL_ROOT}/${rel}")
  endforeach()
  set(sources "")
  foreach(rel IN LISTS ARG_IDLS)
    get_filename_component(name "${rel}" NAME_WE)
    get_filename_component(rel_dir "${rel}" DIRECTORY)
    set(out_dir "${gen_root}/${rel_dir}")
    set(scratch "${scratch_root}/${rel_dir}/${name}")
    set(outputs
      "${out_dir}/${name}.h" "${out_dir}/${name}.cxx"
      "${out_dir}/${name}PubSubTypes.h" "${out_dir}/${name}PubSubTypes.cxx")
    # Every IDL is a dependency: an include may change the generated code of its includers.
    add_custom_command(
      OUTPUT ${outputs}
      COMMAND ${CMAKE_COMMAND} -E rm -rf "${scratch}"
      COMMAND ${CMAKE_COMMAND} -E make_directory "${scratch}" "${out_dir}"
      # -t: fastddsgen preprocesses the IDL and each one it includes into <temp dir>/<Name>.idl.cc, by default
      # /tmp: two IDLs built in parallel that include the same one (Quaternion.idl and PoseStamped.idl) then
      # truncate each other's file, and fastddsgen dies with "project is null" (twice in seven fresh builds).
      COMMAND ${CDIK_FASTDDSGEN} -cs -replace ${include_flags} -t "${scratch}" -d "${scratch}"
        "${ARG_IDL_ROOT}/${rel}" > "${scratch}.log"
      COMMAND ${CMAKE_COMMAND} -E copy
        "${scratch}/${name}.h" "${scratch}/${name}.cxx"
        "${scratch}/${name}PubSubTypes.h" "${scratch}/${name}PubSubTypes.cxx"
        "${out_dir}/"
      DEPENDS ${all_idl_paths}
      COMMENT "fastddsgen ${rel}"
      VERBATIM)
    list(APPEND sources ${outputs})
  endforeach()
  set(${out_sources} ${sources} PARENT_SCOPE)
  set(${out_include_dir} "${gen_root}" PARENT_SCOPE)
endfunction()
