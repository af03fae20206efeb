# Paper Fig. 13: a parallel move 5 m to the side with an obstacle in front, exact localization.
name: fig13_parallel
map: maps/fig13_parallel.grid
start: { x: 25.0, y: 20.0, yaw_deg: 0 }
goal:  { x: 25.0, y: 25.0, yaw_deg: 0 }
localization: { mode: exact }
simulation: { dt_s: 0.01, max_time_s: 300, seed: 1 }
# The paper's method (lattice spline, reversing manoeuvre): with Reeds-Shepp / Dubins curves on
# (the default) the planner's cost model prefers a 69 m forward loop to two gear changes here.
planner: { trajectory: { curve_shortcut: false } }
