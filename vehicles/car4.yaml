# A 4 m passenger car (a small hatchback class; assumed typical figures, not one model's data
# sheet), for the parking-lot family of the peer benchmark (bench/peers/, issue 28 point 5).
# Reference point = centre of the rear axle.
wheelbase: 2.5                # [m]
max_steering_deg: 38.0        # -> min turning radius 2.5 / tan(38 deg) = 3.20 m
length_front: 3.3             # [m] wheelbase + front overhang 0.8 m
length_rear: 0.7              # [m] rear overhang (4.0 m long)
width: 1.75                   # [m]
# Drive figures are not part of the planning benchmark; typical values of a parking manoeuvre.
max_speed_forward: 2.5        # [m/s]
max_speed_backward: 1.5       # [m/s]
max_acceleration: 1.0         # [m/s^2]
max_steering_rate_deg: 30.0   # [deg/s]
steering_dead_time: 0.1       # [s]
steering_time_constant: 0.2   # [s]
speed_time_constant: 0.3      # [s]
arrival_tolerance_m: 0.03     # [m]
arrival_tolerance_deg: 1.0    # [deg]
safety_margin_m: 0.1          # [m]
