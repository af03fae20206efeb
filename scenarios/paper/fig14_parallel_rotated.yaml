# Paper Fig. 14: the parallel move with the target rotated by 180 degrees, exact localization.
name: fig14_parallel_rotated
map: maps/fig14_parallel_rotated.grid
start: { x: 25.0, y: 20.0, yaw_deg: 0 }
goal:  { x: 25.0, y: 25.0, yaw_deg: 180 }
localization: { mode: exact }
simulation: { dt_s: 0.01, max_time_s: 300, seed: 1 }
