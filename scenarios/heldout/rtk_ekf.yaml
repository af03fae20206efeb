# Template for tools/closed_loop_eval: an RTK receiver (fixed 2 cm) with random float episodes
# (30 per hour, 40 s mean) and outages (20 per hour, 15 s mean), the EKF.
localization:
  mode: ekf
  gnss: { nominal: rtk_fixed, float_rate_per_h: 30, float_mean_s: 40, outage_rate_per_h: 20, outage_mean_s: 15 }
simulation: { dt_s: 0.01, max_time_s: 1800, seed: 13 }
