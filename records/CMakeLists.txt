# sorter_records: every fruit on file, in SQLite through Qt SQL (lots, reports, CSV), the thread
# that keeps them for the cell, and the lot's printable report (Qt Gui's paged painting for PDF).
find_package(Qt6 REQUIRED COMPONENTS Sql Gui)
add_library(sorter_records STATIC
  FruitRecord.h
  RecordStore.h RecordStore.cpp
  RecordKeeper.h RecordKeeper.cpp
  LineServer.h LineServer.cpp
  LotReportDocument.h LotReportDocument.cpp
)
target_include_directories(sorter_records PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sorter_records PUBLIC sorter_core Qt6::Core Qt6::Sql Qt6::Gui PRIVATE sorter_warnings)
sorter_precompile(sorter_records ${SORTER_PCH_QT})
