# sorter_ssc32: the SSC-32 protocol and board model, its driver over Qt SerialPort, the simulated
# board on a pseudo-terminal and the in-process simulated controller.
find_package(Qt6 REQUIRED COMPONENTS SerialPort)
add_library(sorter_ssc32 STATIC
  Ssc32Protocol.h Ssc32Protocol.cpp
  SimulatedServos.h SimulatedServos.cpp
  Ssc32Controller.h Ssc32Controller.cpp
  SimulatedServoController.h SimulatedServoController.cpp
  PtyServoSimulator.h PtyServoSimulator.cpp
)
target_link_libraries(sorter_ssc32
  PUBLIC sorter_servo sorter_core Qt6::Core Qt6::SerialPort
  PRIVATE sorter_warnings)
