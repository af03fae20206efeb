# Regression (issue 24): tools/crossing_eval --families fast --first-seed 90108 --last-seed 90108
# --templates scenarios/heldout/exact.yaml --dump-dir D (Thor, 1 m). With the truck's plan
# published, the route through the lane's opening turns left at full lock beside the fence and
# at once right (0.32 m planned clearance): the steering-rate limit, taken over the actuator's
# lag window, let the machine through the flip at 0.27 m/s and its heading overshot by 5 degrees
# into the fence (exact localization). Expected: the flip at a creep, no contact.
localization: {mode: exact}
simulation: {dt_s: 0.01, max_time_s: 1800, seed: 5476592018452886075}
map: fast_90108.grid
start:
  x: 8.689554500817259
  y: 39.931768794619238
  yaw_deg: 136.93591852907909
goal:
  x: 44.301654117021727
  y: 110.99976583938003
  yaw_deg: -165.44643139736289
movers:
  - length: 8.4972682088947558
    width: 3.0410069883596784
    speed: 4.7953292672706471
    start_t: 18.959846479695553
    loop: true
    path:
      -
        - 42.626138526184519
        - 2.4552815342861436
      -
        - 26.323065084918678
        - 141.79681637831371
