%YAML:1.0
---
# Oranges (the paper's Table 5 sorting test), graded by equatorial diameter in the three classes.
name: orange
fruit: orange
mode: physical
g_mm2: 0.05
m_mm2: 0.07
grade_table: ../grades/three-class.yaml
# Shape: the fruit's centre height over its equatorial radius, and its spread from fruit to fruit.
# These match the simulated fruit (flattened by 0 to 6 %); measure a sample of your own fruit
# (height over diameter) and put its mean and standard deviation here.
centre_height_ratio: 0.97
centre_height_sigma: 0.0173
