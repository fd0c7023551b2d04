# sorter_ui: the operator's widgets.
add_library(sorter_ui STATIC MainWindow.h MainWindow.cpp)
target_include_directories(sorter_ui PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sorter_ui PUBLIC sorter_core Qt6::Widgets PRIVATE sorter_warnings)
