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
# What an orange can look like: orange, yellow and green peel in CIELAB (hue 0 red, 90 yellow, 180
# green) at a least chroma; hardly elongated; and the least confidence the sorting loop picks.
colours:
  - { name: orange, hue_from_deg: 30, hue_to_deg: 80, min_chroma: 35 }
  - { name: yellow, hue_from_deg: 80, hue_to_deg: 105, min_chroma: 30 }
  - { name: green, hue_from_deg: 105, hue_to_deg: 150, min_chroma: 20 }
max_aspect: 1.5
min_confidence: 0.5
