# Template for tools/closed_loop_eval: GNSS with correlated error (single point, sigma 1 m,
# first-order Gauss-Markov with tau 60 s), the EKF.
localization: { mode: ekf, gps_sigma_m: 1.0, gps_correlation_time_s: 60 }
simulation: { dt_s: 0.01, max_time_s: 1800, seed: 13 }
