# sorter_core: the geometry core (pure math) and, under io/, its file formats.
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
  io/ArmModelFile.h io/ArmModelFile.cpp
  io/AtomicFile.h io/AtomicFile.cpp
  io/GradeTableFile.h io/GradeTableFile.cpp
  io/YamlNodes.h io/YamlNodes.cpp
)
target_include_directories(sorter_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(sorter_core
  PUBLIC Eigen3::Eigen opencv_core opencv_imgproc opencv_calib3d
  PRIVATE Qt6::Core sorter_warnings)
