# sorter_calibration: Zhang chessboard calibration and the synthetic boards it is tested on.
add_library(sorter_calibration STATIC
  BoardSpec.h BoardSpec.cpp
  BoardDetector.h BoardDetector.cpp
  BoardRenderer.h BoardRenderer.cpp
  CaptureGuide.h CaptureGuide.cpp
  Calibrator.h Calibrator.cpp
  TablePose.h TablePose.cpp
  Uncertainty.h Uncertainty.cpp
  ArmCalibration.h ArmCalibration.cpp
  ArmPoses.h ArmPoses.cpp
  ArmCalibrationCell.h ArmCalibrationCell.cpp
  ArmCalibrationRun.h ArmCalibrationRun.cpp
  SimulatedBoardCamera.h SimulatedBoardCamera.cpp
  CalibrationWorker.h CalibrationWorker.cpp
)
target_include_directories(sorter_calibration PUBLIC ${PROJECT_SOURCE_DIR})
# Qt Core for the wizard's worker object (signals and slots; no widgets).
target_link_libraries(sorter_calibration PUBLIC sorter_core sorter_io opencv_calib3d opencv_imgproc
                      Qt6::Core PRIVATE sorter_warnings)
sorter_precompile(sorter_calibration ${SORTER_PCH_QT})
