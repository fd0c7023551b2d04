# sorter_servo: the one interface to a servo controller, its life cycle and the limits of the servo
# map (Qt Core). The boards themselves are in subfolders.
add_library(sorter_servo STATIC ServoController.h ServoController.cpp)
target_link_libraries(sorter_servo PUBLIC sorter_core Qt6::Core PRIVATE sorter_warnings)

add_subdirectory(ssc32)
