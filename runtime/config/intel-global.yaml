# Global localization on the Intel log: intel.yaml plus KLD-sampling from 50000 particles.
sensor:
  max_range_m: 30
motion:
  alpha1: 0.05
  alpha2: 0.005
  alpha3: 0.03
  alpha4: 0.003
recovery:
  inject: false
particles:
  kld: true
  min_count: 500
  max_count: 50000
