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
# What a tomato can look like: its colours in CIELAB (hue 0 red, 90 yellow, 180 green; a range may
# wrap through 0) at a least chroma, green to red for every ripeness; its most elongated outline
# (plum tomatoes reach 1.7); and the least confidence the sorting loop picks.
colours:
  - { name: "red to orange", hue_from_deg: 345, hue_to_deg: 75, min_chroma: 28 }
  - { name: yellow, hue_from_deg: 75, hue_to_deg: 105, min_chroma: 28 }
  - { name: green, hue_from_deg: 105, hue_to_deg: 150, min_chroma: 20 }
max_aspect: 1.85
min_confidence: 0.5
