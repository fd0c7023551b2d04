%YAML:1.0
---
# The cell the simulation models, and the starting point for a real one: copy it, measure, edit,
# and start sorter with --cell FILE (the path is then remembered). Angles in degrees, lengths in mm.
# Servos in order: base, shoulder, elbow, wrist, gripper. Standard hobby servos: 500 - 2500 us over
# 180 deg; the sign of us_per_deg gives the direction.
servos:
   - { name: base, channel: 0, pulse_at_zero_us: 1500., us_per_deg: 11.111111111111111,
       pulse_limits_us: [ 500., 2500. ], angle_limits_deg: [ -90., 90. ], max_speed_deg_per_s: 180. }
   - { name: shoulder, channel: 1, pulse_at_zero_us: 1500., us_per_deg: 11.111111111111111,
       pulse_limits_us: [ 500., 2500. ], angle_limits_deg: [ -90., 90. ], max_speed_deg_per_s: 180. }
   - { name: elbow, channel: 2, pulse_at_zero_us: 1500., us_per_deg: 11.111111111111111,
       pulse_limits_us: [ 500., 2500. ], angle_limits_deg: [ -90., 90. ], max_speed_deg_per_s: 180. }
   - { name: wrist, channel: 3, pulse_at_zero_us: 1500., us_per_deg: 11.111111111111111,
       pulse_limits_us: [ 500., 2500. ], angle_limits_deg: [ -90., 90. ], max_speed_deg_per_s: 180. }
   - { name: gripper, channel: 4, pulse_at_zero_us: 1500., us_per_deg: 11.111111111111111,
       pulse_limits_us: [ 500., 2500. ], angle_limits_deg: [ 0., 90. ], max_speed_deg_per_s: 300. }
# Drop points of the small, medium and large bins in the arm's base frame.
bins_mm:
   - [ 30., -150., 90. ]
   - [ 100., -115., 90. ]
   - [ 150., -40., 90. ]
bin_radius_mm: 60.
# Joint angles of the waiting pose: raised up over the base, out of the camera's way.
wait_pose_deg: [ 0., 80., -10., 0. ]
gripper_open_deg: 0.
gripper_closed_deg: 70.
approach_above_mm: 40.
# The base on the table: x, y (mm) and the direction of its x axis (deg from the table's x axis).
base_on_table: [ 0., -250., 90. ]
