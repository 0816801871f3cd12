# Error budget: the note's numbers, the models against brute force, totals, ranking, Monte
# Carlo agreement, and the `clino budget` command.
find_package(nlohmann_json REQUIRED)
file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(clino_budget_tests ${_sources})
target_link_libraries(clino_budget_tests PRIVATE clino::host clino_test_support nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
target_compile_definitions(clino_budget_tests PRIVATE
  CLINO_EXE="$<TARGET_FILE:clino>"
  CLINO_BUDGET_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/fixtures"
  CLINO_BUDGET_GAP_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/fixtures_gaps")
add_dependencies(clino_budget_tests clino)
clino_strict_warnings(clino_budget_tests)
gtest_discover_tests(clino_budget_tests DISCOVERY_TIMEOUT 60)
