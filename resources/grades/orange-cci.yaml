%YAML:1.0
---
# Oranges by their colour index CCI = 1000 a* / (L* b*) in CIE L*a*b* (D65): negative for a green
# peel, about 0 where green turns yellow, positive for orange. Each grade holds
# cci_min <= CCI < cci_max (either end may be left out). Green fruit go to degreening, the
# yellow-orange ones to storage, the orange ones to market; set the bounds per variety.
name: orange-cci
grades:
   - { name: "green", cci_max: -5., color: [ 60, 160, 40 ], bin: 1 }
   - { name: "yellow-orange", cci_min: -5., cci_max: 5., color: [ 240, 200, 30 ], bin: 2 }
   - { name: "orange", cci_min: 5., color: [ 250, 120, 0 ], bin: 3 }
