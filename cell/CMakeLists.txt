# sorter_cell: the Cell (the one owner of the threads, the camera, the controller and the loop),
# the sorting loop (a worker over the camera, the detector and a servo controller)
# and the cell simulation's physics.
add_library(sorter_cell STATIC
  ArmCalibrationWorker.h ArmCalibrationWorker.cpp
  Cell.h Cell.cpp
  CellLayout.h
  CellEnvironment.h
  CellSimulation.h CellSimulation.cpp
  CellTypes.h
  CellWorld.h CellWorld.cpp
  CycleVerdict.h CycleVerdict.cpp
  Documents.h Documents.cpp
  FruitRecords.h FruitRecords.cpp
  JogSolver.h JogSolver.cpp
  SortStatistics.h SortStatistics.cpp
  TargetPicker.h TargetPicker.cpp
  SortingLoop.h SortingLoop.cpp
)
target_link_libraries(sorter_cell
  PUBLIC sorter_core sorter_io sorter_records sorter_servo sorter_calibration Qt6::Core
  opencv_imgcodecs
  PRIVATE sorter_warnings)
sorter_precompile(sorter_cell ${SORTER_PCH_QT})
