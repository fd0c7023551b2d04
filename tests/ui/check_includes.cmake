# Fails when a source of DIR includes a concrete worker of the cell: a controller, a camera source,
# the loop or one of its helpers. The window sees the cell only through cell/Cell.h and the values
# of cell/CellTypes.h. Run: cmake -DDIR=ui -P tests/ui/check_includes.cmake
if(NOT DIR)
  message(FATAL_ERROR "give -DDIR=<folder to check>")
endif()
set(forbidden
  "cell/SortingLoop.h" "cell/JogSolver.h" "cell/CellWorld.h" "cell/CellSimulation.h"
  "cell/CellEnvironment.h" "io/CameraService.h"
  "servo/BoardController.h" "servo/ServoBoard.h" "servo/ControllerFactory.h" "servo/ssc32/"
  "io/FrameSource.h" "calibration/SimulatedBoardCamera.h")
file(GLOB_RECURSE sources "${DIR}/*.h" "${DIR}/*.cpp")
if(NOT sources)
  message(FATAL_ERROR "no sources in ${DIR}")
endif()
set(found "")
foreach(f IN LISTS sources)
  file(STRINGS "${f}" lines REGEX "^[ \t]*#[ \t]*include")
  foreach(line IN LISTS lines)
    foreach(bad IN LISTS forbidden)
      string(FIND "${line}" "\"${bad}" at)
      if(at GREATER -1)
        list(APPEND found "${f}: ${line}")
      endif()
    endforeach()
  endforeach()
endforeach()
if(found)
  list(JOIN found "\n  " text)
  message(FATAL_ERROR "concrete workers included (use cell/Cell.h and cell/CellTypes.h):\n  ${text}")
endif()
list(LENGTH sources n)
message(STATUS "${n} sources of ${DIR} include no concrete controller, camera source or loop")
