%YAML:1.0
---
# Three classes by equatorial diameter, coloured as in the paper (small red, medium green, large
# blue). Each grade holds min_mm <= D < max_mm; max_mm -1 means no upper bound; bin is the cell's bin
# (1 to 3, as listed in the cell file) that takes it. The thresholds match the paper's G = 0.05 and
# M = 0.07 mm^2 for a fruit on the optical axis of the default camera.
name: three-class
grades:
   - { name: small, min_mm: 0., max_mm: 50., color: [ 255, 0, 0 ], bin: 1 }
   - { name: medium, min_mm: 50., max_mm: 59., color: [ 0, 255, 0 ], bin: 2 }
   - { name: large, min_mm: 59., max_mm: -1., color: [ 0, 0, 255 ], bin: 3 }
