find_package(benchmark REQUIRED)
# One executable per bench/*_bench.cpp. Each links clino::core; those that include a host
# header (clino/host/...) link clino::host too, so core benchmarks build even while the host
# library does not.
file(GLOB _clino_bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${_clino_bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  file(READ ${src} _clino_bench_text)
  if(_clino_bench_text MATCHES "#include [<\"]clino/host/")
    target_link_libraries(${name} PRIVATE clino::core clino::host benchmark::benchmark benchmark::benchmark_main)
  else()
    target_link_libraries(${name} PRIVATE clino::core benchmark::benchmark benchmark::benchmark_main)
  endif()
  clino_strict_warnings(${name})
endforeach()

# A plain driver for instruction counts under callgrind (scripts/callgrind-update.sh).
add_executable(clino_update_driver update_driver.cpp)
target_link_libraries(clino_update_driver PRIVATE clino::core)
clino_strict_warnings(clino_update_driver)

# err_deg after a disturbance against the real scatter of theta (docs/benchmarks.md). Core
# headers only, so that the same source measures an older tree.
add_executable(static_err_recovery static_err_recovery.cpp)
target_link_libraries(static_err_recovery PRIVATE clino::core)
clino_strict_warnings(static_err_recovery)

# The dynamic inclinometer's accuracy benchmark and its baselines.
add_subdirectory(baselines)
