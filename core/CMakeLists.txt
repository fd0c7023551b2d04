# sorter_core: geometry, motion planning, grading and vision (pure computation: Eigen, OpenCV; no
# I/O, no Qt).
add_library(sorter_core STATIC
  Angles.h
  ArmModel.h ArmModel.cpp
  CameraModel.h CameraModel.cpp
  FruitGeometry.h FruitGeometry.cpp
  Grader.h Grader.cpp
  Grading.h Grading.cpp
  InverseKinematics.h InverseKinematics.cpp
  Kinematics.h Kinematics.cpp
  Result.h
  Text.h Text.cpp
  Workspace.h Workspace.cpp
  motion/PickPlace.h motion/PickPlace.cpp
  motion/ServoMap.h motion/ServoMap.cpp
  vision/Detector.h vision/Detector.cpp
  vision/EmptyTableLearner.h vision/EmptyTableLearner.cpp
  vision/Overlay.h vision/Overlay.cpp
  vision/MarkerFinder.h vision/MarkerFinder.cpp
  vision/Regions.h vision/Regions.cpp
  vision/TableColourModel.h vision/TableColourModel.cpp
  vision/Colour.h vision/Colour.cpp
  vision/ArmOutline.h vision/ArmOutline.cpp
  vision/WorkerPool.h vision/WorkerPool.cpp
  vision/SceneRenderer.h vision/SceneRenderer.cpp
  vision/SkinModel.h vision/SkinModel.cpp
  vision/SyntheticScene.h vision/SyntheticScene.cpp
)
target_include_directories(sorter_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sorter_core
  PUBLIC Eigen3::Eigen opencv_core opencv_imgproc opencv_calib3d
  PRIVATE sorter_warnings)

sorter_precompile(sorter_core)
