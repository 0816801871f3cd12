# Simulator: every error term against its configured value (statistics with tolerances from
# the sample count), truth consistency, profile timing, reproducibility, `clino simulate`.
file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(clino_sim_tests ${_sources})
target_link_libraries(clino_sim_tests PRIVATE clino::host clino_test_support GTest::gtest GTest::gtest_main)
target_compile_definitions(clino_sim_tests PRIVATE CLINO_EXE="$<TARGET_FILE:clino>"
                                                   CLINO_TEST_SENSOR_DIR="${PROJECT_SOURCE_DIR}/data/sensors"
                                                   CLINO_SIM_TEST_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")
add_dependencies(clino_sim_tests clino)
clino_strict_warnings(clino_sim_tests)
gtest_discover_tests(clino_sim_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS sim)
