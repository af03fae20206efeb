# Thor, the 18 t wheeled excavator of the paper (docs/FORMATS.md, "Vehicle"; assumed typical figures of a Volvo
# EW180-class machine). Reference point = centre of the rear axle. Keys = VehicleParams fields,
# angles in degrees (*_deg). tests/io/test_config_io.cpp keeps this file equal to the built-in
# defaults (include/sitenav/core/vehicle.hpp).
wheelbase: 2.8                # [m]
max_steering_deg: 30.0        # -> min turning radius 4.85 m, max curvature 0.206 1/m
length_front: 6.0             # [m] footprint ahead of the rear axle
length_rear: 3.0              # [m] footprint behind the rear axle
width: 2.55                   # [m]
max_speed_forward: 1.4        # [m/s] (5 km/h)
max_speed_backward: 0.8       # [m/s]
max_acceleration: 0.5         # [m/s^2]
max_steering_rate_deg: 20.0   # [deg/s]
steering_dead_time: 0.2       # [s]
steering_time_constant: 0.3   # [s]
speed_time_constant: 0.5      # [s]
arrival_tolerance_m: 0.05     # [m] on the mark: the follower re-approaches until this close
arrival_tolerance_deg: 0.5    # [deg]
safety_margin_m: 0.25         # [m] added to half the width when growing obstacles; planned clearance
