%YAML:1.0
---
image_width: 800
image_height: 600
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 6.1883538503655120e+02, 0., 3.9615636286176584e+02, 0.,
       6.1919787319237128e+02, 2.9659692866531617e+02, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 1.4458641275385750e-04, -5.7143480218826405e-02,
       2.9442261042334490e-03, 3.3329174479747374e-04,
       7.7676990740440779e-02 ]
distortion_model: full
rms_px: 6.7564379380804507e-02
board:
   cols: 9
   rows: 6
   square_mm: 25.
views:
   -
      name: "board_000_000.png"
      rms_px: 4.0957171917257562e-02
   -
      name: "board_000_001.png"
      rms_px: 4.6841673299370855e-02
   -
      name: "board_000_002.png"
      rms_px: 5.4783955555534274e-02
   -
      name: "board_000_003.png"
      rms_px: 8.1786885205719903e-02
   -
      name: "board_000_004.png"
      rms_px: 7.8578310241720864e-02
   -
      name: "board_000_005.png"
      rms_px: 3.3111017819900883e-02
   -
      name: "board_000_006.png"
      rms_px: 3.6379867080998725e-02
   -
      name: "board_000_007.png"
      rms_px: 5.9788557419078937e-02
   -
      name: "board_000_008.png"
      rms_px: 9.8489254096320117e-02
   -
      name: "board_000_009.png"
      rms_px: 6.3327445823472217e-02
   -
      name: "board_000_010.png"
      rms_px: 7.3115073091500088e-02
   -
      name: "board_000_011.png"
      rms_px: 9.9959824518158116e-02
date: "2026-12-17T16:21:35Z"
