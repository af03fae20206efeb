# Paper Fig. 15c: the parallel move 5 m to the side with an obstacle in front (Fig. 13 set-up)
# with GPS noise sigma 2 m (white, 10 Hz) and 0.25 deg IMU yaw noise;
# localization simple (the paper's: latest fix + latest yaw).
# Same map, start and goal as fig13_parallel.yaml; only the localization differs.
# No per-scenario widening of the lateral-error abort: the follower scales it by the estimate's
# own uncertainty (max(3 m, 6 sigma across the path), controller.lateral_abort_sigmas).
name: fig15c_parallel_gps2
map: maps/fig13_parallel.grid
start: { x: 25.0, y: 20.0, yaw_deg: 0 }
goal:  { x: 25.0, y: 25.0, yaw_deg: 0 }
localization: { mode: simple, gps_sigma_m: 2, gps_rate_hz: 10, imu_yaw_sigma_deg: 0.25 }
simulation: { dt_s: 0.01, max_time_s: 300, seed: 1 }
# The paper's method, as in fig13_parallel.yaml (the reversing manoeuvre; with curves the
# planner's cost model prefers a forward loop here).
planner: { trajectory: { curve_shortcut: false } }
# The paper's follower: no uncertainty rule and no re-approach (docs/TRACKING.md); the
# _ekf twin drives with both.
controller: { uncertainty_k: 0, max_corrections: 0 }
