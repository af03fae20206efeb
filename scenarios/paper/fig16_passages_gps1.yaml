# Paper Fig. 16: the long drive through passages (Fig. 12b set-up)
# with GPS noise sigma 1 m (white, 10 Hz) and 0.25 deg IMU yaw noise;
# localization simple (the paper's: latest fix + latest yaw).
# Same map, start and goal as fig12b_passages.yaml; only the localization differs.
# No per-scenario widening of the lateral-error abort: the follower scales it by the estimate's
# own uncertainty (max(3 m, 6 sigma across the path), controller.lateral_abort_sigmas).
name: fig16_passages_gps1
map: maps/fig12b_passages.grid
start: { x: 15.0, y: 80.0, yaw_deg: 0 }
goal:  { x: 160.0, y: 50.0, yaw_deg: 0 }
localization: { mode: simple, gps_sigma_m: 1, gps_rate_hz: 10, imu_yaw_sigma_deg: 0.25 }
simulation: { dt_s: 0.01, max_time_s: 600, seed: 1 }
# The paper's follower: no uncertainty rule and no re-approach (docs/TRACKING.md); the
# _ekf twin drives with both.
controller: { uncertainty_k: 0, max_corrections: 0 }
