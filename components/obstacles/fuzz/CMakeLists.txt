# The OctoMap decoder's libFuzzer target. Built with clang, either as part of a clang build of cdik
# (-DCDIK_FUZZ=ON) or on its own by components/obstacles/CMakeLists.txt as a clang sub-build of a gcc build.
# Only the decoder and octomap (the reference it is checked against) go in: no FCL, Eigen or core.
cmake_minimum_required(VERSION 3.25)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(cdik_obstacles_fuzz LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  find_package(octomap REQUIRED)
endif()
if(NOT CDIK_OBSTACLES_DIR)
  set(CDIK_OBSTACLES_DIR "${CMAKE_CURRENT_SOURCE_DIR}/..")
endif()

add_executable(cdik_fuzz_octomap_decoder
  "${CMAKE_CURRENT_SOURCE_DIR}/fuzz_octomap_decoder.cpp" "${CDIK_OBSTACLES_DIR}/src/octomap_decoder.cpp")
target_include_directories(cdik_fuzz_octomap_decoder PRIVATE "${CDIK_OBSTACLES_DIR}/include" "${CDIK_OBSTACLES_DIR}/tests")
target_compile_options(cdik_fuzz_octomap_decoder PRIVATE
  -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -Wall -Wextra -Werror)
target_link_options(cdik_fuzz_octomap_decoder PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(cdik_fuzz_octomap_decoder PRIVATE octomap octomath)
