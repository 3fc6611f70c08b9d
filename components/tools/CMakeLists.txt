# cdik tools: the offline tracker, the circumnavigation reference, Table I, and the benchmarks.
add_library(cdik_tools STATIC
  src/baselines.cpp src/bimanual_path.cpp src/circumnavigation.cpp src/track_output.cpp src/tracker.cpp
  src/tracking_metrics.cpp src/trajectory_csv.cpp)
cdik_strict_warnings(cdik_tools)
target_include_directories(cdik_tools PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(cdik_tools PUBLIC cdik_core cdik_reference)

foreach(app IN ITEMS track circumnavigation table1)
  add_executable(cdik-${app} apps/cdik_${app}.cpp)
  cdik_strict_warnings(cdik-${app})
  target_link_libraries(cdik-${app} PRIVATE cdik_tools CLI11::CLI11)
  install(TARGETS cdik-${app} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endforeach()
# The bimanual scene's path of the report (deploy/report.sh).
add_executable(cdik-bimanual-path apps/cdik_bimanual_path.cpp)
cdik_strict_warnings(cdik-bimanual-path)
target_link_libraries(cdik-bimanual-path PRIVATE cdik_tools CLI11::CLI11)
install(TARGETS cdik-bimanual-path RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# cdik-measure reads OctoMap files with the octomap library itself, not with cdik's decoder.
add_executable(cdik-measure apps/cdik_measure.cpp)
cdik_strict_warnings(cdik-measure)
target_link_libraries(cdik-measure PRIVATE cdik_tools CLI11::CLI11 octomap octomath)
install(TARGETS cdik-measure RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(CDIK_BUILD_BENCHMARKS)
  add_executable(cdik_bench_cycle bench/bench_cycle.cpp)
  cdik_strict_warnings(cdik_bench_cycle)
  target_link_libraries(cdik_bench_cycle PRIVATE cdik_tools benchmark::benchmark)
endif()

if(CDIK_BUILD_TESTS)
  file(GLOB cdik_tools_test_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/tests/*.cpp")
  cdik_add_gtest(cdik_tools_tests SOURCES ${cdik_tools_test_sources} LIBS cdik_tools)
  # deploy/report_figures.py (the report's tables and figures) on synthetic runs, with the venv's numpy and
  # matplotlib; skipped (77) without them.
  add_test(NAME cdik_report_figures
    COMMAND bash -c "[ -x \"$0\" ] || { echo \"SKIP: no $0\"; exit 77; }; exec \"$0\" \"$1\""
            "${CDIK_VENV}/bin/python" "${PROJECT_SOURCE_DIR}/deploy/test_report_figures.py")
  set_tests_properties(cdik_report_figures PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 60 LABELS "unit;report")
endif()
