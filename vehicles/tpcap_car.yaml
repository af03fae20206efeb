# TPCAP passenger car (IEEE ITSC 2022 trajectory planning competition for automated parking),
# used by the peer benchmark (bench/peers/, docs/benchmarks/peers.md) on the 20 TPCAP cases.
# Reference point = centre of the rear axle (docs/FORMATS.md, "Conventions"). Figures from the TPCAP rules as quoted in
# ../shared/data/README.md: wheelbase 2.8 m, front overhang 0.96 m, rear overhang 0.929 m,
# width 1.942 m; a typical car's maximum steering of 0.75 rad (= 42.9718 deg), which gives a
# minimum turning radius of 2.8 / tan(0.75) = 3.006 m.
wheelbase: 2.8
max_steering_deg: 42.97183463481174   # 0.75 rad
length_front: 3.76                    # wheelbase + front overhang (2.8 + 0.96)
length_rear: 0.929                    # rear overhang
width: 1.942
# Drive figures are not part of the planning benchmark; typical values of a parking manoeuvre.
max_speed_forward: 2.5
max_speed_backward: 1.5
max_acceleration: 1.0
max_steering_rate_deg: 30.0
steering_dead_time: 0.1
steering_time_constant: 0.2
speed_time_constant: 0.3
