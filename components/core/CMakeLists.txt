# cdik_core: the algorithm, with no DDS in it: robot and scene model, kinematics, collision,
# constrained dynamics (Delassus LCP, PGS), optimal controller, and the one step() per cycle.
file(GLOB cdik_core_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp"
  "${CMAKE_CURRENT_SOURCE_DIR}/src/distance/*.cpp")
add_library(cdik_core SHARED ${cdik_core_sources})
add_library(cdik::core ALIAS cdik_core)
set_target_properties(cdik_core PROPERTIES EXPORT_NAME core OUTPUT_NAME cdik_core)
cdik_strict_warnings(cdik_core)
# Where package://cdik_description (the embedded robots) is found without any environment set up.
# Installed, the share folder is found relative to libcdik_core.so itself first: a package installed under another
# prefix than CMAKE_INSTALL_PREFIX (cpack's /usr, or a `dpkg-deb -x` root) finds its own description.
file(RELATIVE_PATH cdik_lib_to_share "/${CMAKE_INSTALL_LIBDIR}" "/${CMAKE_INSTALL_DATADIR}")
target_compile_definitions(cdik_core PRIVATE CDIK_LIB_TO_SHARE_DIR="${cdik_lib_to_share}"
  CDIK_BUILD_SHARE_DIR="${PROJECT_BINARY_DIR}/share" CDIK_INSTALL_SHARE_DIR="${CMAKE_INSTALL_FULL_DATADIR}")
target_include_directories(cdik_core PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>"
  "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
target_link_libraries(cdik_core
  PUBLIC Eigen3::Eigen fcl
  PRIVATE assimp::assimp urdfdom::urdfdom_model yaml-cpp Qhull::qhull_r spdlog::spdlog)

install(TARGETS cdik_core EXPORT cdikTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

if(CDIK_BUILD_TESTS)
  # The distance kernel's random cases, measured by the kernel and by the reference: shared by the tests and the
  # distance benchmark.
  # (cdik_reference is defined after this folder: the link resolves at generation time.)
  add_library(cdik_core_distance_cases STATIC tests/support/distance_cases.cpp)
  cdik_strict_warnings(cdik_core_distance_cases)
  target_include_directories(cdik_core_distance_cases PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/tests")
  target_link_libraries(cdik_core_distance_cases PUBLIC cdik_core cdik_reference fcl)
  file(GLOB cdik_core_test_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/tests/*.cpp")
  if(cdik_core_test_sources)
    cdik_add_gtest(cdik_core_tests SOURCES ${cdik_core_test_sources} LIBS cdik_core cdik_core_distance_cases fcl)
  endif()
  if(CDIK_BUILD_BENCHMARKS)
    # The kernel against the reference over millions of pairs (deploy/bench.sh): prints the figures.
    add_executable(cdik-distance-check bench/distance_check.cpp)
    cdik_strict_warnings(cdik-distance-check)
    target_compile_definitions(cdik-distance-check PRIVATE CDIK_SHARED_DIR="${CDIK_SHARED_DIR}")
    target_link_libraries(cdik-distance-check PRIVATE cdik_core_distance_cases CLI11::CLI11 Threads::Threads)
  endif()
  # Replaces malloc for the whole process: its own executable.
  cdik_add_gtest(cdik_core_alloc_tests SOURCES tests/alloc/test_step_allocations.cpp LIBS cdik_core)
endif()

# The embedded robot descriptions (URDF + convex collision meshes of the UR10e and UR5), generated at build
# time into ${PROJECT_BINARY_DIR}/share/cdik_description, a package://cdik_description tree.
add_executable(cdik_make_description tools/make_description.cpp)
cdik_strict_warnings(cdik_make_description)
target_link_libraries(cdik_make_description PRIVATE cdik_core)
set(cdik_description_dir "${PROJECT_BINARY_DIR}/share/cdik_description")
set(cdik_description_urdfs "${cdik_description_dir}/urdf/ur10e.urdf" "${cdik_description_dir}/urdf/ur5.urdf")
set(cdik_description_meshes "")
foreach(robot ur10e ur5)
  foreach(mesh base shoulder upperarm forearm wrist1 wrist2 wrist3)
    list(APPEND cdik_description_meshes "${cdik_description_dir}/meshes/${robot}/collision/${mesh}.stl")
  endforeach()
endforeach()
add_custom_command(
  OUTPUT ${cdik_description_urdfs}
  BYPRODUCTS ${cdik_description_meshes}
  COMMAND cdik_make_description "${PROJECT_BINARY_DIR}/share"
  DEPENDS cdik_make_description
  COMMENT "Generating the embedded robot descriptions in ${cdik_description_dir}"
  VERBATIM)
add_custom_target(cdik_description ALL DEPENDS ${cdik_description_urdfs})
install(DIRECTORY ${PROJECT_BINARY_DIR}/share/cdik_description DESTINATION ${CMAKE_INSTALL_DATADIR})
# test_embedded_description.cpp parses the URDFs with urdfdom, which cdik_core links privately.
if(TARGET cdik_core_tests)
  target_link_libraries(cdik_core_tests PRIVATE urdfdom::urdfdom_model)
endif()
