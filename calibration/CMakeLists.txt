# sorter_calibration: Zhang chessboard calibration and the table pose (issue 4). Nothing is built
# here yet: the folder and target name are reserved so that the layering stays as STYLE.md lays out.
