# sorter_records: every fruit on file, in SQLite through Qt SQL (lots, reports, CSV).
find_package(Qt6 REQUIRED COMPONENTS Sql)
add_library(sorter_records STATIC
  FruitRecord.h
  RecordStore.h RecordStore.cpp
)
target_include_directories(sorter_records PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sorter_records PUBLIC sorter_core Qt6::Core Qt6::Sql PRIVATE sorter_warnings)
