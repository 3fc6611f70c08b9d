# A consumer outside the cdik tree: find_package(cdik) from an install prefix and link cdik::msgs.
# Driven by run_find_package_test.sh, which installs cdik and points CMAKE_PREFIX_PATH at the prefix.
cmake_minimum_required(VERSION 3.25)
project(cdik_find_package_consumer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(cdik REQUIRED)
if(NOT TARGET cdik::msgs)
  message(FATAL_ERROR "find_package(cdik) succeeded but gave no cdik::msgs target")
endif()

add_executable(print_pose_stamped_type_name main.cpp)
target_link_libraries(print_pose_stamped_type_name PRIVATE cdik::msgs)
