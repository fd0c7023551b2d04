# sorter_core: the geometry core and the vision algorithms (pure computation, no I/O).
add_library(sorter_core STATIC
  Angles.h
  ArmModel.h ArmModel.cpp
  CameraModel.h CameraModel.cpp
  FruitGeometry.h FruitGeometry.cpp
  Grading.h Grading.cpp
  InverseKinematics.h InverseKinematics.cpp
  Kinematics.h Kinematics.cpp
  Result.h
  Workspace.h Workspace.cpp
  motion/PickPlace.h motion/PickPlace.cpp
  motion/ServoMap.h motion/ServoMap.cpp
  servo/Ssc32Protocol.h servo/Ssc32Protocol.cpp
  servo/SimulatedServos.h servo/SimulatedServos.cpp
  vision/Detector.h vision/Detector.cpp
  vision/EmptyTableLearner.h vision/EmptyTableLearner.cpp
  vision/Overlay.h vision/Overlay.cpp
  vision/Regions.h vision/Regions.cpp
  vision/TableColourModel.h vision/TableColourModel.cpp
  vision/WorkerPool.h vision/WorkerPool.cpp
  vision/SceneRenderer.h vision/SceneRenderer.cpp
  vision/SyntheticScene.h vision/SyntheticScene.cpp
)
target_include_directories(sorter_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sorter_core
  PUBLIC Eigen3::Eigen opencv_core opencv_imgproc opencv_calib3d
  PRIVATE sorter_warnings)

add_subdirectory(io)
add_subdirectory(hw)
add_subdirectory(cell)
