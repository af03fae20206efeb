# Regression (issue 24, "Why"): as why24_full_lane.yaml, the lane from y = 6 to y = 34. Every run
# said `reached` with 218-435 ticks of `mover_contacts`: the machine stopped with its rear in the
# lane and the truck drove through it (a contact while standing was not counted). Expected:
# never a contact; `reached` when the plan is published, `reached` or `blocked` when it is not.
map: why24_yard.grid
start: {x: 8, y: 8, yaw_deg: 0}
goal: {x: 52, y: 32, yaw_deg: 90}
localization: {mode: exact}
simulation: {dt_s: 0.01, max_time_s: 900, seed: 1}
movers:
  - {length: 8, width: 3, speed: 2, start_t: 3, loop: true, path: [[44, 6], [44, 34]]}
