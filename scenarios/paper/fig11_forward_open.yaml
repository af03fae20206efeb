# Paper Fig. 11: simple forward driving in the open, exact localization (the paper's
# "virtual localization sensor"). The target lies straight ahead: trivial path planning (Fig. 6).
name: fig11_forward_open
map: maps/fig11_open.grid
start: { x: 12.0, y: 20.0, yaw_deg: 0 }
goal:  { x: 60.0, y: 20.0, yaw_deg: 0 }
localization: { mode: exact }
simulation: { dt_s: 0.01, max_time_s: 300, seed: 1 }
