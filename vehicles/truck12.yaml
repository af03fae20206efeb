# A 12 m rigid three-axle truck (a tipper or concrete mixer; assumed typical figures, not one
# model's data sheet), for evaluations on other machines than Thor (issue 24, issue 28).
# Reference point = centre of the rear (tandem) axle group.
wheelbase: 6.0                # [m] front axle to the tandem's centre
max_steering_deg: 38.0        # -> min turning radius 7.68 m
length_front: 8.6             # [m] wheelbase + front overhang 2.6 m
length_rear: 3.4              # [m] rear overhang (12 m long)
width: 2.55                   # [m]
max_speed_forward: 3.0        # [m/s] on site
max_speed_backward: 1.0       # [m/s]
max_acceleration: 0.6         # [m/s^2]
max_steering_rate_deg: 15.0   # [deg/s]
steering_dead_time: 0.2       # [s]
steering_time_constant: 0.3   # [s]
speed_time_constant: 0.6      # [s]
arrival_tolerance_m: 0.10     # [m]
arrival_tolerance_deg: 1.0    # [deg]
safety_margin_m: 0.25         # [m]
