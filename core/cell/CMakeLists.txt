#sorter_cell : the cell simulation's physics and the sorting loop (a worker over the camera, the
#detector and a servo controller).
add_library(sorter_cell STATIC CellWorld.h CellWorld.cpp JogSolver.h JogSolver.cpp SortingLoop.h
                            SortingLoop.cpp)
    target_link_libraries(
        sorter_cell PUBLIC sorter_core sorter_io sorter_hw Qt6::Core PRIVATE sorter_warnings)
