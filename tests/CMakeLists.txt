# One Qt Test executable per area, mirroring the source folders.
#
# Waits inside the tests are multiplied by SORTER_TEST_TIME_FACTOR (tests/support/TestTime.h), and
# so are ctest's timeouts here: a sanitizer build runs the same tests several times slower.
set(SORTER_TEST_TIME_FACTOR 1 CACHE STRING "Multiplier of the tests' waits and ctest timeouts")
find_package(Qt6 REQUIRED COMPONENTS SerialPort Network)

function(sorter_add_test name source label)
  qt_add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE Qt6::Test sorter_warnings ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS ${label})
  set_property(TEST ${name} APPEND PROPERTY ENVIRONMENT
               SORTER_TEST_TIME_FACTOR=${SORTER_TEST_TIME_FACTOR})
  sorter_test_timeout(${name} 600)
endfunction()

function(sorter_test_timeout name seconds)
  math(EXPR scaled "${seconds} * ${SORTER_TEST_TIME_FACTOR}")
  set_tests_properties(${name} PROPERTIES TIMEOUT ${scaled})
endfunction()

# Longest first, in the sanitizer build: with no timing history (a fresh clone, as in CI) ctest
# runs tests in this order of cost, so that its tst_calibration (124 s there) does not start last
# on a core of its own. The costs are seconds measured in the main build on the CI machine. The
# main build keeps the order of the tests' numbers: there, running tst_mainwindow and
# tst_calibration side by side slowed both (132 and 135 s, against 95 and 63 s) and the main
# tests took 341 s instead of 285 s.
function(sorter_test_costs)
  foreach(pair IN ITEMS tst_mainwindow:95 tst_calibration:63 tst_cli:47 tst_vision:30
                        tst_servosim:25 tst_cell:18 tst_appstart:17 tst_detectoralloc:17
                        tst_servocontroller:12 tst_configfiles:8)
    string(REPLACE ":" ";" nc "${pair}")
    list(GET nc 0 name)
    list(GET nc 1 cost)
    if(TEST ${name})
      set_tests_properties(${name} PROPERTIES COST ${cost})
    endif()
  endforeach()
endfunction()

sorter_add_test(tst_kinematics core/tst_kinematics.cpp unit sorter_core)
sorter_add_test(tst_cameramodel core/tst_cameramodel.cpp unit sorter_core opencv_calib3d)
sorter_add_test(tst_grading core/tst_grading.cpp unit sorter_core)
sorter_add_test(tst_ssc32 servo/tst_ssc32.cpp unit sorter_servo)
# The servo firmware's hardware-free parts, compiled for the host (in the sanitizer build too).
sorter_add_test(tst_firmwarelogic firmware/tst_firmwarelogic.cpp unit)
target_sources(tst_firmwarelogic PRIVATE ${PROJECT_SOURCE_DIR}/firmware/src/Motion.cpp
               ${PROJECT_SOURCE_DIR}/firmware/src/Protocol.cpp
               ${PROJECT_SOURCE_DIR}/firmware/src/LineReader.cpp)
sorter_add_test(tst_motion core/tst_motion.cpp unit sorter_core)
sorter_add_test(tst_vision core/tst_vision.cpp unit sorter_core)
sorter_add_test(tst_armoutline core/tst_armoutline.cpp unit sorter_core)
sorter_add_test(tst_colour core/tst_colour.cpp unit sorter_core)
sorter_add_test(tst_regions core/tst_regions.cpp unit sorter_core)
target_sources(tst_regions PRIVATE support/AllocationCounter.cpp support/AllocationCounter.h)
sorter_add_test(tst_detectoralloc core/tst_detectoralloc.cpp unit sorter_core)
target_sources(tst_detectoralloc PRIVATE support/AllocationCounter.cpp support/AllocationCounter.h)
sorter_add_test(tst_framesources io/tst_framesources.cpp unit sorter_io)
sorter_add_test(tst_configfiles io/tst_configfiles.cpp unit sorter_io)
target_compile_definitions(tst_configfiles PRIVATE SORTER_RESOURCES="${PROJECT_SOURCE_DIR}/resources")

sorter_add_test(tst_records records/tst_records.cpp unit sorter_records)
sorter_add_test(tst_calibration calibration/tst_calibration.cpp unit sorter_calibration sorter_io)
sorter_add_test(tst_armcalibration calibration/tst_armcalibration.cpp unit sorter_calibration)
sorter_add_test(tst_targetpicker cell/tst_targetpicker.cpp unit sorter_cell)
sorter_add_test(tst_sortstatistics cell/tst_sortstatistics.cpp unit sorter_cell)
sorter_add_test(tst_cell cell/tst_cell.cpp integration sorter_cell Qt6::Network)
sorter_test_timeout(tst_cell 300)
sorter_add_test(tst_servocontroller servo/tst_servocontroller.cpp integration sorter_servo)

# Label placement is geometry over QRectF alone: built from its one source, so that the sanitizer
# build, which has no window, runs it too.
sorter_add_test(tst_labellayout ui/tst_labellayout.cpp unit Qt6::Core)
target_sources(tst_labellayout PRIVATE ${PROJECT_SOURCE_DIR}/ui/LabelLayout.cpp)
set_property(TEST tst_labellayout APPEND PROPERTY ENVIRONMENT QT_QPA_PLATFORM=offscreen)

# The command line and the window: not built in a sanitizer build (SORTER_BUILD_GUI off).
if(NOT SORTER_BUILD_GUI)
  sorter_test_costs()
  return()
endif()

sorter_add_test(tst_cli app/tst_cli.cpp integration sorter_io sorter_records Qt6::Network)
# Real photographs with their labels live beside the checkout (shared/real), never inside it.
set(SORTER_REAL_PHOTOS "${PROJECT_SOURCE_DIR}/../shared/real")
target_compile_definitions(tst_cli PRIVATE SORTER_CLI="$<TARGET_FILE:sorter-cli>"
                           SORTER_RESOURCES="${PROJECT_SOURCE_DIR}/resources"
                           SORTER_REAL_PHOTOS="${SORTER_REAL_PHOTOS}")
add_dependencies(tst_cli sorter-cli)

sorter_add_test(tst_servosim app/tst_servosim.cpp integration sorter_servo)
target_compile_definitions(tst_servosim PRIVATE SORTER_CLI="$<TARGET_FILE:sorter-cli>"
                           SORTER_RESOURCES="${PROJECT_SOURCE_DIR}/resources")
add_dependencies(tst_servosim sorter-cli)
# Busy threads on every core for about two minutes: alone, so that it loads no other test.
sorter_add_test(tst_servoload servo/tst_servoload.cpp load sorter_servo sorter_io)
target_compile_definitions(tst_servoload PRIVATE SORTER_CLI="$<TARGET_FILE:sorter-cli>"
                           SORTER_RESOURCES="${PROJECT_SOURCE_DIR}/resources")
add_dependencies(tst_servoload sorter-cli)
set_tests_properties(tst_servoload PROPERTIES RUN_SERIAL TRUE)

sorter_add_test(tst_mainwindow ui/tst_mainwindow.cpp gui sorter_runtime sorter_ui opencv_imgcodecs)
set_property(TEST tst_mainwindow APPEND PROPERTY ENVIRONMENT QT_QPA_PLATFORM=offscreen)
sorter_test_timeout(tst_mainwindow 300)
target_compile_definitions(tst_mainwindow PRIVATE SORTER_RESOURCES="${PROJECT_SOURCE_DIR}/resources"
                           SORTER_CLI="$<TARGET_FILE:sorter-cli>")
add_dependencies(tst_mainwindow sorter-cli) # the operator's servo-sim, as a process

# The real binary on what it finds at start: settings and data folders of its own.
sorter_add_test(tst_appstart app/tst_appstart.cpp gui)
target_compile_definitions(tst_appstart PRIVATE SORTER_APP="$<TARGET_FILE:sorter>"
                           SORTER_RESOURCES="${PROJECT_SOURCE_DIR}/resources")
add_dependencies(tst_appstart sorter)

# The real binary on a real X server: starts, shows its window, exits cleanly.
find_program(XVFB_RUN xvfb-run REQUIRED)
add_test(NAME sorter_starts_under_xvfb
         COMMAND ${XVFB_RUN} -a -s "-screen 0 1366x768x24" $<TARGET_FILE:sorter> --quit-after 800)
set_tests_properties(sorter_starts_under_xvfb PROPERTIES LABELS gui TIMEOUT 60)
add_test(NAME sorter_starts_offscreen COMMAND $<TARGET_FILE:sorter> --quit-after 300)
set_tests_properties(sorter_starts_offscreen PROPERTIES LABELS gui ENVIRONMENT QT_QPA_PLATFORM=offscreen
                     TIMEOUT 60)

# The .deb made from this build, unpacked into a scratch root, runs from there (CPack needs
# dpkg-dev and file, which tools/setup.sh installs).
add_test(NAME deb_installs_and_runs
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/packaging/deb_installs.sh ${CMAKE_BINARY_DIR})
set_tests_properties(deb_installs_and_runs PROPERTIES LABELS package TIMEOUT 300)

# Every string of the window translated into Simplified Chinese.
find_package(Qt6 REQUIRED COMPONENTS LinguistTools)
add_test(NAME translations_complete
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/i18n_complete.sh $<TARGET_FILE:Qt6::lupdate>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(translations_complete PROPERTIES LABELS unit TIMEOUT 120)
# The servo firmware on a simulated ATmega328P, the SSC-32 driver against it through a pty.
if(TARGET sorter_avrsim)
  sorter_add_test(tst_firmware firmware/tst_firmware.cpp integration sorter_avrsim sorter_servo)
  target_compile_definitions(tst_firmware PRIVATE SORTER_FIRMWARE_ELF="${SORTER_FIRMWARE_ELF}"
                             SORTER_FIRMWARE_TEST_ELF="${SORTER_FIRMWARE_TEST_ELF}"
                             SORTER_CLI="$<TARGET_FILE:sorter-cli>")
  add_dependencies(tst_firmware sorter-firmware sorter-firmware-test sorter-cli)
endif()

# ... and the cell's threads speak it at run time, under the contexts lupdate wrote.
sorter_add_test(tst_translations cell/tst_translations.cpp unit sorter_cell sorter_servo sorter_io
                sorter_calibration)
qt_add_translations(tst_translations TS_FILES ${PROJECT_SOURCE_DIR}/i18n/sorter_zh_CN.ts)

# The window reaches the cell only through cell/Cell.h: no concrete controller, camera source or
# loop header in ui/. The second test shows the check fails on a folder that does include one.
add_test(NAME ui_includes COMMAND ${CMAKE_COMMAND} -DDIR=${PROJECT_SOURCE_DIR}/ui
         -P ${CMAKE_CURRENT_SOURCE_DIR}/ui/check_includes.cmake)
add_test(NAME ui_includes_refuses_a_worker COMMAND ${CMAKE_COMMAND}
         -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/ui/fixtures/concrete
         -P ${CMAKE_CURRENT_SOURCE_DIR}/ui/check_includes.cmake)
set_tests_properties(ui_includes ui_includes_refuses_a_worker PROPERTIES LABELS unit)
set_tests_properties(ui_includes_refuses_a_worker PROPERTIES PASS_REGULAR_EXPRESSION
                     "concrete workers included.*Panel.cpp: #include \"servo/ssc32/")
