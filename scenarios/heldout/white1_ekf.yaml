# Template for tools/closed_loop_eval: white GPS noise sigma 1 m at 10 Hz, the EKF.
localization: { mode: ekf, gps_sigma_m: 1.0 }
simulation: { dt_s: 0.01, max_time_s: 1800, seed: 13 }
