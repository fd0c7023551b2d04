%YAML:1.0
---
# Tomatoes in the paper's three classes (Table 3, Fig. 13): red small, green medium, blue large.
name: tomato
fruit: tomato
mode: paper
g_mm2: 0.05
m_mm2: 0.07
grade_table: ../grades/three-class.yaml
# Shape: the fruit's centre height over its equatorial radius, and its spread from fruit to fruit.
# These match the simulated fruit (flattened by 0 to 6 %); measure a sample of your own fruit
# (height over diameter) and put its mean and standard deviation here.
centre_height_ratio: 0.97
centre_height_sigma: 0.0173
