# Regression (issue 24): tools/crossing_eval --families corner --first-seed 99012 --last-seed 99012
# --templates scenarios/heldout/correlated_ekf.yaml --dump-dir D (Thor, 1 m). With the truck's
# plan published, the crossing chosen at the lane's far end took the route past a pile at less
# than the clearance the uncertainty rule needs under correlated 1 m GNSS (the wide route's):
# the machine stopped uncertain there. Expected: the next crossing, whose route keeps it.
localization: {mode: ekf, gps_sigma_m: 1.0, gps_correlation_time_s: 60}
simulation: {dt_s: 0.01, max_time_s: 1800, seed: 2343343839768524682}
map: corner_99012.grid
start:
  x: 19.273888678548108
  y: 34.350406422660441
  yaw_deg: 11.68701109498963
goal:
  x: 58.170058091547453
  y: 19.800088480638824
  yaw_deg: -29.477842297955878
movers:
  - length: 7.3265880755587691
    width: 2.9484677295009134
    speed: 2.3076588947356758
    start_t: 24.723298563120235
    loop: true
    path:
      -
        - 39.393607420402638
        - 2.7133862862184568
      -
        - 39.393607420402638
        - 30.097396608495952
      -
        - 83.051069584476309
        - 30.097396608495952
