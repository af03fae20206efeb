# Template for tools/closed_loop_eval (map, start and goal come from the manoeuvre generator):
# exact localization (the paper's virtual localization sensor), default planner and follower.
localization: { mode: exact }
simulation: { dt_s: 0.01, max_time_s: 1800, seed: 13 }
