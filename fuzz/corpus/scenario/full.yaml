map: maps/site.grid
start: { x: 10.0, y: 12.0, yaw_deg: 0 }
goal:  { x: 80.0, y: 40.0, yaw_deg: 90 }
planner: { gear_change_cost: 20, trajectory: { curve_shortcut: true, hybrid: { max_time_s: 1 } } }
controller: { look_ahead_base: 2.0, kp1: 1.0, goal_position_tolerance: 0.3 }
localization: { mode: ekf, gps_sigma_m: 1.0, imu_yaw_sigma_deg: 0.25, gps_rate_hz: 10, ekf: { gate_chi2: 16 } }
simulation: { dt_s: 0.01, max_time_s: 600, seed: 1 }
