# The fuzz targets of everything cdik decodes from outside (issue 15): the node's config reader, the scene reader
# (its YAML, and the URDF of its robots), the pose and joint-state checks, the parameter requests. With -DCDIK_FUZZ=ON they are built with clang as one
# sub-build (targets/); each test runs one for 20 s from the seeds cdik-fuzz-seeds writes and is skipped when the
# targets are not built. deploy/fuzz.sh runs them for long. (The OctoMap decoder's target is in components/obstacles.)
add_executable(cdik-fuzz-seeds write_seeds.cpp)
cdik_strict_warnings(cdik-fuzz-seeds)
target_include_directories(cdik-fuzz-seeds PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}"
  "${PROJECT_SOURCE_DIR}/components/obstacles/tests")
target_compile_definitions(cdik-fuzz-seeds PRIVATE CDIK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(cdik-fuzz-seeds PRIVATE cdik_core cdik_msgs cdik_ros_dds cdik_obstacles octomap octomath fastrtps)

set(cdik_fuzz_targets node_config scene_file scene_urdf pose_validation joint_state_validation parameter_request)
set(cdik_fuzz_dir "")  # stays empty when the targets are not built: the tests skip
if(CDIK_FUZZ)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    set(CDIK_CLANGXX "${CMAKE_CXX_COMPILER}")
  else()
    find_program(CDIK_CLANGXX NAMES clang++ clang++-14)
  endif()
  if(CDIK_CLANGXX)
    include(ExternalProject)
    set(cdik_fuzz_dir "${CMAKE_CURRENT_BINARY_DIR}/targets")
    set(cdik_fuzz_executables "")
    foreach(target IN LISTS cdik_fuzz_targets)
      list(APPEND cdik_fuzz_executables "${cdik_fuzz_dir}/cdik_fuzz_${target}")
    endforeach()
    ExternalProject_Add(cdik_fuzz_targets_build
      SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/targets"
      BINARY_DIR "${cdik_fuzz_dir}"
      CMAKE_ARGS -DCMAKE_CXX_COMPILER=${CDIK_CLANGXX} -DCMAKE_BUILD_TYPE=RelWithDebInfo
                 "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only"
                 -DCDIK_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                 # components/msgs generates there (CdikIdl.cmake: <its binary dir>/gen).
                 -DCDIK_MSGS_GEN_DIR=${PROJECT_BINARY_DIR}/components/msgs/gen
                 -DCDIK_SHARE_DIR=${PROJECT_BINARY_DIR}/share
                 -DCDIK_ROS_DDS_LIBRARY=$<TARGET_FILE:cdik_ros_dds>
      DEPENDS cdik_msgs cdik_ros_dds cdik_description
      BUILD_ALWAYS ON
      INSTALL_COMMAND ""
      BUILD_BYPRODUCTS ${cdik_fuzz_executables})
  else()
    message(WARNING "CDIK_FUZZ: no clang++ found; the fuzz targets are not built (their tests are skipped)")
  endif()
endif()

foreach(target IN LISTS cdik_fuzz_targets)
  add_test(NAME cdik_fuzz_${target}
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz_target.sh" "${cdik_fuzz_dir}/cdik_fuzz_${target}"
            "$<TARGET_FILE:cdik-fuzz-seeds>" "${CMAKE_CURRENT_BINARY_DIR}/runs/${target}" --seconds 20)
  set_tests_properties(cdik_fuzz_${target} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 180 LABELS "unit;fuzz")
endforeach()
