# sorter-bench: Google Benchmark timings of the hot paths (never timed assertions in tests).
find_package(benchmark REQUIRED)
add_executable(sorter-bench bench_main.cpp bench_geometry.cpp bench_vision.cpp bench_calibration.cpp)
target_link_libraries(sorter-bench PRIVATE sorter_core sorter_calibration benchmark::benchmark sorter_warnings)
