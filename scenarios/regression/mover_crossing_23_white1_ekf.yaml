# Regression (issue 16): tools/live_eval --template scenarios/heldout/white1_ekf.yaml, family
# mover_crossing, site 23, run 0 (--dump-dir, seed from --runs-csv). The machine braked for the
# returning truck with its progress taken from where braking began and drove off while the truck
# still touched it: a collision. Expected: reached, no contact.
localization: {mode: ekf, gps_sigma_m: 1.0}
simulation: {dt_s: 0.01, max_time_s: 1800, seed: 3647136228738344969}
map: mover_crossing_23.grid
start:
  x: 18.254567117923401
  y: 60.750451855907002
  yaw_deg: -3.9133650997096798
goal:
  x: 213.68557943174193
  y: 40.653652673272909
  yaw_deg: 0.54075130676649985
movers:
  - length: 8
    width: 3
    speed: 2.6717691059286226
    start_t: 18.617663324998823
    loop: true
    path:
      -
        - 85.838783027124634
        - 5
      -
        - 85.838783027124634
        - 101
