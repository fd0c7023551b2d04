# libFuzzer targets, one per reader. The readers (io/) and the SSC-32 protocol are compiled
# again here with libFuzzer's coverage instrumentation (edges counted, comparisons traced), which
# only these executables carry; everything else is the sanitizer build's. tools/setup.sh fuzz
# runs them.
get_target_property(io_sources sorter_io SOURCES)
list(TRANSFORM io_sources PREPEND ${PROJECT_SOURCE_DIR}/io/)
add_library(sorter_io_fuzz STATIC ${io_sources})
target_link_libraries(sorter_io_fuzz
  PUBLIC sorter_core Qt6::Core opencv_imgcodecs opencv_videoio
  PRIVATE sorter_warnings PkgConfig::LIBEXIF)
target_compile_options(sorter_io_fuzz PRIVATE -fsanitize=fuzzer-no-link)

function(sorter_add_fuzzer name source)
  add_executable(${name} ${source} FuzzInput.h)
  target_link_libraries(${name} PRIVATE sorter_warnings ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

sorter_add_fuzzer(fuzz_arm fuzz_arm.cpp sorter_io_fuzz)
sorter_add_fuzzer(fuzz_cell fuzz_cell.cpp sorter_io_fuzz)
sorter_add_fuzzer(fuzz_profile fuzz_profile.cpp sorter_io_fuzz)
sorter_add_fuzzer(fuzz_gradetable fuzz_gradetable.cpp sorter_io_fuzz)
sorter_add_fuzzer(fuzz_calibration fuzz_calibration.cpp sorter_io_fuzz)
sorter_add_fuzzer(fuzz_image fuzz_image.cpp sorter_io_fuzz)
# The protocol stands alone (no other project code): compiled into its target, instrumented.
sorter_add_fuzzer(fuzz_ssc32reply fuzz_ssc32reply.cpp)
target_sources(fuzz_ssc32reply PRIVATE ${PROJECT_SOURCE_DIR}/servo/ssc32/Ssc32Protocol.cpp)
