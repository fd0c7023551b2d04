# sorter-bench: Google Benchmark timings of the hot paths (never timed assertions in tests).
find_package(benchmark REQUIRED)
add_executable(sorter-bench bench_main.cpp bench_geometry.cpp bench_vision.cpp bench_calibration.cpp bench_servo.cpp bench_gui.cpp bench_records.cpp)
target_link_libraries(sorter-bench PRIVATE sorter_core sorter_calibration sorter_servo sorter_io sorter_records sorter_runtime benchmark::benchmark sorter_warnings)
