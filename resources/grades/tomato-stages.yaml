%YAML:1.0
---
# Tomatoes by ripeness: the six colour stages of the USDA's standards for fresh tomatoes, by the
# share of the visible skin that shows a change from green (breakers at most 10 %, turning at most
# 30 %), pink or red (pink at most 60 %, light red over 60 %) and red (red over 90 %). Stages are
# green, breakers, turning, pink, light_red and red; a grade takes one stage or a run of them
# ([first, last]). No size is given: every size. Three bins: for a far market, for a near one,
# and ripe for sale.
name: tomato-stages
grades:
   - { name: "green", stage: green, color: [ 40, 150, 40 ], bin: 1 }
   - { name: "breakers", stage: breakers, color: [ 150, 190, 40 ], bin: 1 }
   - { name: "turning", stage: turning, color: [ 230, 200, 40 ], bin: 2 }
   - { name: "pink", stage: pink, color: [ 250, 140, 120 ], bin: 2 }
   - { name: "light red", stage: light_red, color: [ 240, 80, 60 ], bin: 3 }
   - { name: "red", stage: red, color: [ 200, 0, 0 ], bin: 3 }
