# The Intel Research Lab log (../shared/datasets/logs/intel-corrected.log.gz) replayed over its
# own 5 cm map: docs/performance.md#mcl. Everything else keeps the defaults of docs/mcl.md.
sensor:
  max_range_m: 30          # the SICK's readings reach 25 m; 81.83 m marks a no-return
motion:                    # a little above the synthetic odometry noise (0.02, 0.002, 0.01, 0.001)
  alpha1: 0.05
  alpha2: 0.005
  alpha3: 0.03
  alpha4: 0.003
  uncertain_short_direction: true   # sideways LIDAR steps of the turns: docs/mcl.md "Motion"
gating:                    # the log is already thinned: 1 of its 909 reference increments is below
  min_distance_m: 0        # the default gate, so gating would only skip the scans whose synthetic
  min_angle_deg: 0         # odometry noise fakes standing still (docs/performance.md#mcl)
recovery:
  inject: false            # w_fast / w_slow sits at 0.3..0.6 on this log while the pose is right
