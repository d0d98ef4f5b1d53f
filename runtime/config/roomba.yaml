# The robot: Roomba 500/600 with an RPLIDAR A1 (12 m, 0.15 m minimum, no-returns as 0). The
# defaults of docs/mcl.md are the appendices' choices; this file records the mounting offset
# once it has been measured (docs/frames.md).
sensor:
  max_range_m: 12
  min_range_m: 0.15
  mount_x_m: 0.0
  mount_y_m: 0.0
  mount_yaw_deg: 0
particles:
  count: 500
