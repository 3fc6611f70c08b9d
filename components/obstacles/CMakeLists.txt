# cdik_obstacles: OctoMap ingestion without DDS. Decodes octomap_msgs payloads (streaming, validated), crops them
# to the robots' reach, merges occupied voxels into boxes, builds the loop's query structure, and hands complete
# snapshots to the control loop without a lock (core::DynamicObstacleSource).
file(GLOB cdik_obstacles_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
add_library(cdik_obstacles SHARED ${cdik_obstacles_sources})
add_library(cdik::obstacles ALIAS cdik_obstacles)
set_target_properties(cdik_obstacles PROPERTIES EXPORT_NAME obstacles OUTPUT_NAME cdik_obstacles)
cdik_strict_warnings(cdik_obstacles)
target_include_directories(cdik_obstacles PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>"
  "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
target_link_libraries(cdik_obstacles
  PUBLIC cdik_core octomap octomath Threads::Threads
  PRIVATE yaml-cpp)

install(TARGETS cdik_obstacles EXPORT cdikTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# The decoder's libFuzzer target (needs clang with libFuzzer: Debian's clang + libclang-rt-14-dev). A gcc build
# builds it as a small clang sub-build of fuzz/ (decoder sources only); the tests then run it for a bounded time.
set(cdik_obstacles_fuzzer "")
if(CDIK_FUZZ)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    add_subdirectory(fuzz)
    set(cdik_obstacles_fuzzer "$<TARGET_FILE:cdik_fuzz_octomap_decoder>")
  else()
    find_program(CDIK_CLANGXX NAMES clang++ clang++-14)
    if(CDIK_CLANGXX)
      include(ExternalProject)
      ExternalProject_Add(cdik_fuzz_octomap_decoder_build
        SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/fuzz"
        BINARY_DIR "${CMAKE_CURRENT_BINARY_DIR}/fuzz"
        CMAKE_ARGS -DCMAKE_CXX_COMPILER=${CDIK_CLANGXX} -DCMAKE_BUILD_TYPE=RelWithDebInfo
                   -DCDIK_OBSTACLES_DIR=${CMAKE_CURRENT_SOURCE_DIR}
        BUILD_ALWAYS ON
        INSTALL_COMMAND ""
        BUILD_BYPRODUCTS "${CMAKE_CURRENT_BINARY_DIR}/fuzz/cdik_fuzz_octomap_decoder")
      set(cdik_obstacles_fuzzer "${CMAKE_CURRENT_BINARY_DIR}/fuzz/cdik_fuzz_octomap_decoder")
    else()
      message(WARNING "CDIK_FUZZ: no clang++ found; the decoder fuzzer is not built")
    endif()
  endif()
endif()

if(CDIK_BUILD_TESTS)
  file(GLOB cdik_obstacles_test_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.cpp")
  cdik_add_gtest(cdik_obstacles_tests SOURCES ${cdik_obstacles_test_sources} LIBS cdik_obstacles fcl LABELS obstacles)
  target_include_directories(cdik_obstacles_tests PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/tests")
  target_compile_definitions(cdik_obstacles_tests PRIVATE CDIK_OBSTACLES_FUZZER="${cdik_obstacles_fuzzer}")
  if(TARGET cdik_fuzz_octomap_decoder_build)
    add_dependencies(cdik_obstacles_tests cdik_fuzz_octomap_decoder_build)
  elseif(TARGET cdik_fuzz_octomap_decoder)
    add_dependencies(cdik_obstacles_tests cdik_fuzz_octomap_decoder)
  endif()
  # Heap allocations are counted by replacing the global allocator, which must not leak into other tests:
  # its own executable.
  cdik_add_gtest(cdik_obstacles_alloc_tests SOURCES tests/alloc_free_query.cpp LIBS cdik_obstacles fcl
    LABELS obstacles)
  target_include_directories(cdik_obstacles_alloc_tests PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/tests")
endif()

if(CDIK_BUILD_BENCHMARKS)
  add_executable(cdik_bench_obstacles bench/bench_obstacles.cpp)
  cdik_strict_warnings(cdik_bench_obstacles)
  target_include_directories(cdik_bench_obstacles PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/tests")
  target_link_libraries(cdik_bench_obstacles PRIVATE cdik_obstacles benchmark::benchmark)
  target_compile_definitions(cdik_bench_obstacles PRIVATE CDIK_SHARED_DIR="${CDIK_SHARED_DIR}")
  if(CDIK_BUILD_NODE)
    # The paper's circumnavigation as the loop's task (cdik_tools comes with the node, defined later).
    target_link_libraries(cdik_bench_obstacles PRIVATE cdik_tools)
    target_compile_definitions(cdik_bench_obstacles PRIVATE CDIK_HAVE_TOOLS=1)
  endif()
endif()

# The acceptance run of issue 4: the circumnavigation with the box as an OctoMap. cdik_tools is defined later
# (components/tools), with the node; the name resolves at generate time.
if(CDIK_BUILD_NODE)
  add_executable(cdik-octomap-table bench/octomap_circumnavigation.cpp)
  cdik_strict_warnings(cdik-octomap-table)
  target_include_directories(cdik-octomap-table PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/tests")
  target_link_libraries(cdik-octomap-table PRIVATE cdik_obstacles cdik_tools CLI11::CLI11)
endif()
