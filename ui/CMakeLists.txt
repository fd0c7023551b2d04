# sorter_ui: the operator's widgets (Qt Widgets, Qt Charts) over the loop's and the controller's
# value structs and signals.
find_package(Qt6 REQUIRED COMPONENTS Charts SerialPort)
add_library(sorter_ui STATIC
  ArmCalibrationDialog.h ArmCalibrationDialog.cpp
  CalibrationPages.h CalibrationPages.cpp
  CalibrationWizard.h CalibrationWizard.cpp
  CellPanel.h CellPanel.cpp
  CellView.h CellView.cpp
  ConnectionPanel.h ConnectionPanel.cpp
  GradeTableEditor.h GradeTableEditor.cpp
  GradingPanel.h GradingPanel.cpp
  ColourTeacher.h ColourTeacher.cpp
  JogPanel.h JogPanel.cpp
  LabelLayout.h LabelLayout.cpp
  LiveView.h LiveView.cpp
  LogPanel.h LogPanel.cpp
  MainWindow.h MainWindow.cpp
  ModelPanel.h ModelPanel.cpp
  PaperThresholds.h PaperThresholds.cpp
  ProfileChooser.h ProfileChooser.cpp
  RecordsPanel.h RecordsPanel.cpp
  SizeHistogram.h SizeHistogram.cpp
  StateBanner.h StateBanner.cpp
  StatisticsPanel.h StatisticsPanel.cpp
  WindowMenus.cpp
)
target_include_directories(sorter_ui PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sorter_ui PUBLIC sorter_core sorter_cell sorter_calibration sorter_io sorter_records Qt6::Widgets
                      Qt6::Charts Qt6::SerialPort PRIVATE sorter_warnings)
# The operator's guide (Help) is the README's operator sections, read from the program itself.
qt_add_resources(sorter_ui help PREFIX /sorter/help BASE ${PROJECT_SOURCE_DIR}
                 FILES ${PROJECT_SOURCE_DIR}/README.md)
sorter_precompile(sorter_ui ${SORTER_PCH_QT} <QtWidgets>)
