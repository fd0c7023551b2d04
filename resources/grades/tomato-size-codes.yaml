%YAML:1.0
---
# Round tomatoes by size code, UNECE-style (diameter scale of the FFV-36 kind; check the edition
# your contract names). Each grade holds min_mm <= D < max_mm; max_mm -1 means no upper bound.
# The cell has three bins (1 to 3, as listed in the cell file): seven codes share them, so each
# grade says which bin takes it.
name: tomato-size-codes
grades:
   - { name: "code 7", min_mm: 35., max_mm: 40., color: [ 255, 170, 0 ], bin: 1 }
   - { name: "code 6", min_mm: 40., max_mm: 47., color: [ 255, 0, 0 ], bin: 1 }
   - { name: "code 5", min_mm: 47., max_mm: 57., color: [ 200, 0, 120 ], bin: 2 }
   - { name: "code 4", min_mm: 57., max_mm: 67., color: [ 0, 255, 0 ], bin: 2 }
   - { name: "code 3", min_mm: 67., max_mm: 82., color: [ 0, 160, 255 ], bin: 3 }
   - { name: "code 2", min_mm: 82., max_mm: 102., color: [ 0, 0, 255 ], bin: 3 }
   - { name: "code 1", min_mm: 102., max_mm: -1., color: [ 120, 0, 255 ], bin: 3 }
