# A 0.5 m indoor robot for the ROS map_server maps of ../shared/data/ros_maps (0.05 m cells).
# Car-like (Ackermann), reference point = centre of the rear axle.
wheelbase: 0.3                # [m]
max_steering_deg: 35.0        # -> min turning radius 0.43 m
length_front: 0.4             # [m]
length_rear: 0.1              # [m] (0.5 m long)
width: 0.4                    # [m]
max_speed_forward: 0.5        # [m/s]
max_speed_backward: 0.3       # [m/s]
max_acceleration: 0.5         # [m/s^2]
max_steering_rate_deg: 90.0   # [deg/s]
steering_dead_time: 0.05      # [s]
steering_time_constant: 0.1   # [s]
speed_time_constant: 0.2      # [s]
arrival_tolerance_m: 0.02     # [m] the follower re-approaches until it is this close
arrival_tolerance_deg: 1.0    # [deg]
safety_margin_m: 0.05         # [m] grown obstacles and planned clearance (Thor: 0.25)
