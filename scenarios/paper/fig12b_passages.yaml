# Paper Fig. 12b: a long drive through passages with obstacles on both sides (two gates in
# walls, container rows, material piles), exact localization.
name: fig12b_passages
map: maps/fig12b_passages.grid
start: { x: 15.0, y: 80.0, yaw_deg: 0 }
goal:  { x: 160.0, y: 50.0, yaw_deg: 0 }
localization: { mode: exact }
simulation: { dt_s: 0.01, max_time_s: 600, seed: 1 }
