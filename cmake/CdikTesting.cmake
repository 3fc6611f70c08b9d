# cdik_add_gtest(<name> SOURCES <files...> LIBS <targets...> [LABELS <labels...>])
# One GoogleTest executable; its cases are discovered at test time (so a sanitizer build does not
# run tests while building). Tests get CDIK_SHARED_DIR so that those using ../shared can skip cleanly.
function(cdik_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  cdik_strict_warnings(${name})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    CDIK_SHARED_DIR="${CDIK_SHARED_DIR}" CDIK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS unit ENVIRONMENT "CDIK_SHARED_DIR=${CDIK_SHARED_DIR}")
  if(ARG_LABELS)
    # gtest_discover_tests cannot carry a list-valued property (its argument parsing splits
    # "unit;msgs" and shifts every later key/value pair), so the extra labels go on the directory,
    # which ctest applies to every test defined in it, discovered ones included.
    set_property(DIRECTORY APPEND PROPERTY LABELS ${ARG_LABELS})
  endif()
endfunction()
