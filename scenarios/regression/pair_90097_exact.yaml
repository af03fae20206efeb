# Regression (issue 24): tools/crossing_eval --families pair --first-seed 90097 --last-seed 90097
# --templates scenarios/heldout/exact.yaml --dump-dir D (Thor, 1 m). Two trucks shuttle on one
# lane. With their plans published, each truck's lane got an opening of its own, and moving one
# on left the other's lane boxes across it: five crossing replans in 8 s, the whole lane opened,
# then 600 s waiting beside its middle (blocked). Expected: one opening per lane, shared by the
# trucks on it; the machine reaches.
localization: {mode: exact}
simulation: {dt_s: 0.01, max_time_s: 1800, seed: 16365796201084164139}
map: pair_90097.grid
start:
  x: 41.507049899544455
  y: 18.487172837408458
  yaw_deg: 73.402480324561765
goal:
  x: 65.491748702039047
  y: 24.209832248838374
  yaw_deg: 164.05983256996893
movers:
  - length: 8.8083741153362709
    width: 3.0949192960883085
    speed: 1.7189057279880047
    start_t: 57.816345580952976
    loop: true
    path:
      -
        - 49.683086288631749
        - 3.9669639030183141
      -
        - 56.230604165010348
        - 58.306234160494547
  - length: 8.8083741153362709
    width: 3.0949192960883085
    speed: 1.7117390368795651
    start_t: 19.565672253580978
    loop: true
    path:
      -
        - 49.683086288631749
        - 3.9669639030183141
      -
        - 56.230604165010348
        - 58.306234160494547
