# sorter_servo: the servo controllers. The ServoController interface (life cycle, states, the servo
# map's limits), the shared controller over a ServoBoard (the moves, the e-stop, faults), the
# factory with the table of controller kinds, and one subfolder per board family: ssc32/ holds the
# SSC-32's protocol and board model, its driver, its simulator on a pseudo-terminal and the
# in-process simulated controller.
find_package(Qt6 REQUIRED COMPONENTS SerialPort)
add_library(sorter_servo STATIC
  ServoController.h ServoController.cpp
  ServoBoard.h
  BoardController.h BoardController.cpp
  ByteLink.h
  SerialLink.h SerialLink.cpp
  lsc/LscProtocol.h lsc/LscProtocol.cpp
  lsc/LscController.h lsc/LscController.cpp
  lsc/LscMemoryLink.h lsc/LscMemoryLink.cpp
  ControllerFactory.h ControllerFactory.cpp
  ssc32/Ssc32Protocol.h ssc32/Ssc32Protocol.cpp
  ssc32/SimulatedServos.h ssc32/SimulatedServos.cpp
  ssc32/Ssc32Controller.h ssc32/Ssc32Controller.cpp
  ssc32/SimulatedServoController.h ssc32/SimulatedServoController.cpp
  SimulatedDevice.h
  PtyServoSimulator.h PtyServoSimulator.cpp
)
target_link_libraries(sorter_servo
  PUBLIC sorter_core Qt6::Core Qt6::SerialPort
  PRIVATE sorter_warnings)
sorter_precompile(sorter_servo ${SORTER_PCH_QT})
