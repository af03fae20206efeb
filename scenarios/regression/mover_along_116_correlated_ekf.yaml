# Regression (issue 16): tools/live_eval --template scenarios/heldout/correlated_ekf.yaml, family
# mover_along, site 116. The truck turns off the route and parks beside it, inside the margin
# the machine keeps from movers under 1 m GNSS: the machine yielded until blocked. Expected:
# the parked truck is taken into the map and planned around (reached).
localization: {mode: ekf, gps_sigma_m: 1.0, gps_correlation_time_s: 60}
simulation: {dt_s: 0.01, max_time_s: 1800, seed: 13}
map: mover_along_116.grid
start:
  x: 24.441393941903861
  y: 38.79113040522013
  yaw_deg: -19.430764173645265
goal:
  x: 205.84196002829532
  y: 35.060911154941905
  yaw_deg: 15.056389179788278
movers:
  - length: 8
    width: 3
    speed: 0.74043189309444835
    start_t: 0
    loop: false
    path:
      -
        - 57.704374793745721
        - 34.660137485553889
      -
        - 62.668570785656044
        - 34.062845133433655
      -
        - 67.632766777566331
        - 33.46555278131342
      -
        - 72.596962769476676
        - 32.868260429193185
      -
        - 77.561158761387034
        - 32.270968077072943
      -
        - 82.525354753297336
        - 31.673675724952709
      -
        - 87.489550745207694
        - 31.076383372832467
      -
        - 92.453746737117996
        - 30.479091020712225
      -
        - 94.318807442573757
        - 12.124862733978951
