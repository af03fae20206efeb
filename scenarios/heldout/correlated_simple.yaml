# Template for tools/closed_loop_eval: correlated GNSS error (sigma 1 m, tau 60 s), the paper's
# simple localization (latest fix + latest IMU yaw).
localization: { mode: simple, gps_sigma_m: 1.0, gps_correlation_time_s: 60 }
simulation: { dt_s: 0.01, max_time_s: 1800, seed: 13 }
