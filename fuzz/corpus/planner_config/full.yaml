block_size_cells: 4
safety_margin: 0.25
backward_factor: 2
gear_change_cost: 20
allow_backward: true
max_time_s: 5
trajectory:
  required_clearance_m: 0.25
  smoothing_lengths_m: [2, 4]
  fallback_block_divisors: [2]
  curve_radius_factors: [1.1, 1.3]
  hybrid: { cell_m: 0.5, headings: 72, refinements: 1 }
