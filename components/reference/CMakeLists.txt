# cdik_reference: distances by brute force over feature pairs, certified by a separating slab, sharing no code
# with the core's kernel (core/distance). The independent check of every distance figure cdik publishes: the
# kernel's tests and benchmark, cdik-table1, cdik-track. Slow, never in the loop.
add_library(cdik_reference STATIC src/reference_distance.cpp src/scene_distance.cpp)
add_library(cdik::reference ALIAS cdik_reference)
cdik_strict_warnings(cdik_reference)
target_include_directories(cdik_reference PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(cdik_reference PUBLIC cdik_core fcl)

if(CDIK_BUILD_TESTS)
  cdik_add_gtest(cdik_reference_tests SOURCES tests/test_scene_distance.cpp tests/test_clearance_kept.cpp LIBS cdik_reference)
endif()
