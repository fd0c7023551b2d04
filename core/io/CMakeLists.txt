# sorter_io: file formats and frame sources (Qt Core, OpenCV persistence, imgcodecs, videoio).
add_library(sorter_io STATIC
  ArmModelFile.h ArmModelFile.cpp
  AtomicFile.h AtomicFile.cpp
  GradeTableFile.h GradeTableFile.cpp
  YamlNodes.h YamlNodes.cpp
)
target_link_libraries(sorter_io
  PUBLIC sorter_core Qt6::Core
  PRIVATE sorter_warnings)
