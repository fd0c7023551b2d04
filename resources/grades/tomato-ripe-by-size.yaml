%YAML:1.0
---
# Ripe tomatoes by size, the rest apart: light red or red fruit below 59 mm to bin 1, from 59 mm
# to bin 2; every less ripe fruit (green to pink, any size) to bin 3. A grade may give a size
# (min_mm <= D < max_mm, max_mm -1 for no upper bound), a colour (a stage or a run of stages),
# or both; no two grades may hold the same fruit.
name: tomato-ripe-by-size
grades:
   - { name: "ripe small", stage: [ light_red, red ], min_mm: 0., max_mm: 59., color: [ 255, 0, 0 ], bin: 1 }
   - { name: "ripe large", stage: [ light_red, red ], min_mm: 59., max_mm: -1., color: [ 0, 0, 255 ], bin: 2 }
   - { name: "not ripe", stage: [ green, pink ], color: [ 0, 200, 0 ], bin: 3 }
