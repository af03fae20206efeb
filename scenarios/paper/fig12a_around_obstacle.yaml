# Paper Fig. 12a: a long drive around a simple obstacle (a material pile), exact localization.
name: fig12a_around_obstacle
map: maps/fig12a_obstacle.grid
start: { x: 15.0, y: 40.0, yaw_deg: 0 }
goal:  { x: 125.0, y: 40.0, yaw_deg: 0 }
localization: { mode: exact }
simulation: { dt_s: 0.01, max_time_s: 600, seed: 1 }
