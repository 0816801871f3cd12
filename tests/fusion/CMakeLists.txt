# The dynamic inclinometer: the filter as a component (configuration, invariants, bad input,
# checkpoints, float vs double), simulated scenarios with truth, the offline smoother, the
# parameter files, `clino fuse`, and the BROAD trials (scored here and by the reference
# scorer). `ctest -L fusion` runs them; the BROAD tests skip when the trials are absent.
file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(clino_fusion_tests ${_sources})
target_link_libraries(clino_fusion_tests PRIVATE clino::host clino_test_support GTest::gtest GTest::gtest_main)
target_compile_definitions(clino_fusion_tests PRIVATE
  CLINO_EXE="$<TARGET_FILE:clino>"
  CLINO_TEST_BROAD_DIR="${CLINO_BROAD_DIR}"
  CLINO_TEST_SCORER="${PROJECT_SOURCE_DIR}/../shared/tools/score_inclination.py"
  CLINO_TEST_SENSOR_DIR="${PROJECT_SOURCE_DIR}/data/sensors")
add_dependencies(clino_fusion_tests clino)
clino_strict_warnings(clino_fusion_tests)
gtest_discover_tests(clino_fusion_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS fusion)

# The host no-heap proof replaces malloc/new for its whole program: a separate executable.
add_subdirectory(no_heap)

# The Cortex-M4F budget of the filter (14 KB flash, 1.125 KB RAM): built and measured by the script;
# skipped (77) without arm-none-eabi-g++.
add_test(NAME fusion_cortex_m4f_size
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/broad-benchmark-embedded.sh ${CMAKE_CURRENT_BINARY_DIR}/m4f)
set_tests_properties(fusion_cortex_m4f_size PROPERTIES LABELS fusion SKIP_RETURN_CODE 77)
