# Regression (issue 24, "Why"): a fenced 60 x 40 m yard, Thor from (8, 8, 0) to (52, 32, 90), one
# 8 x 3 m dump truck at 2 m/s shuttling on x = 44 between y = 2 and y = 38 (wall to wall), exact
# localization. With start_t 3, 6, ..., 27 s, 9 of 12 runs ended in `collision`: the machine
# entered the lane while the truck headed for its end, the truck turned round and the machine
# could not get out in time. Expected: never a contact; `reached` when the plan is published
# (plan_known), `reached` or `blocked` (naming the truck) when it is not.
# (tests/cli/test_simulate.cpp drives it for every start_t, with and without plan_known.)
map: why24_yard.grid
start: {x: 8, y: 8, yaw_deg: 0}
goal: {x: 52, y: 32, yaw_deg: 90}
localization: {mode: exact}
simulation: {dt_s: 0.01, max_time_s: 900, seed: 1}
movers:
  - {length: 8, width: 3, speed: 2, start_t: 3, loop: true, path: [[44, 2], [44, 38]]}
