# Global localization on the Intel log: intel.yaml plus KLD-sampling from 50000 particles.
sensor:
  max_range_m: 30
motion:
  alpha1: 0.05
  alpha2: 0.005
  alpha3: 0.03
  alpha4: 0.003
  uncertain_short_direction: true   # sideways LIDAR steps of the turns: docs/mcl.md "Motion"
gating:                    # the log is already thinned: 1 of its 909 reference increments is below
  min_distance_m: 0        # the default gate, so gating would only skip the scans whose synthetic
  min_angle_deg: 0         # odometry noise fakes standing still (docs/performance.md#mcl)
recovery:
  inject: false
particles:
  kld: true
  min_count: 500
  max_count: 50000
