%YAML:1.0
---
# The paper's manipulator (Zhou et al. 2020, Table 1). Lengths in mm, angles in degrees.
# D-H convention: T_i = Rz(q_i + theta_offset) Tz(d) Tx(a) Rx(alpha); the gripper points along x4.
name: paper
servo_count: 5
dh:
   - { a_mm: 0., d_mm: 95., alpha_deg: 90., theta_offset_deg: 0. }
   - { a_mm: 80., d_mm: 0., alpha_deg: 0., theta_offset_deg: 0. }
   - { a_mm: 91.92, d_mm: 0., alpha_deg: 0., theta_offset_deg: 0. }
   - { a_mm: 112.36, d_mm: 0., alpha_deg: 90., theta_offset_deg: 0. }
# Hobby servos: +-90 deg around each joint's zero.
joint_limits_deg:
   - [ -90., 90. ]
   - [ -90., 90. ]
   - [ -90., 90. ]
   - [ -90., 90. ]
# When the requested tool pitch is out of reach, the IK tries the nearest pitch in this range.
pitch_search_deg: { min: -90., max: -45., step: 1. }
