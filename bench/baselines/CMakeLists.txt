# The dynamic inclinometer's benchmarks: accuracy on the BROAD trials against the baselines of
# this folder (clino_fusion_broad), and the per-update cost (fusion_bench, from bench/).
if(DEFINED CLINO_BROAD_DIR)
  set(_clino_broad_default ${CLINO_BROAD_DIR})
else()
  set(_clino_broad_default ${PROJECT_SOURCE_DIR}/../shared/data/broad)
endif()
add_executable(clino_fusion_broad ${PROJECT_SOURCE_DIR}/bench/fusion_broad.cpp)
target_include_directories(clino_fusion_broad PRIVATE ${PROJECT_SOURCE_DIR}/bench)
target_link_libraries(clino_fusion_broad PRIVATE clino::host)
target_compile_definitions(clino_fusion_broad PRIVATE CLINO_DEFAULT_BROAD_DIR="${_clino_broad_default}")
clino_strict_warnings(clino_fusion_broad)
set_target_properties(clino_fusion_broad PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# The honesty of err_deg on the simulator's profiles with the parts' own figures.
add_executable(clino_fusion_honesty ${PROJECT_SOURCE_DIR}/bench/fusion_honesty.cpp)
target_link_libraries(clino_fusion_honesty PRIVATE clino::host)
clino_strict_warnings(clino_fusion_honesty)
set_target_properties(clino_fusion_honesty PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# A plain driver for instruction counts under callgrind (scripts/broad-benchmark-speed.sh).
add_executable(clino_fusion_update_driver ${PROJECT_SOURCE_DIR}/bench/fusion_update_driver.cpp)
target_link_libraries(clino_fusion_update_driver PRIVATE clino::core)
clino_strict_warnings(clino_fusion_update_driver)
