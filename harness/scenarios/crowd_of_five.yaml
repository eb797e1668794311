# Five people walking criss-cross through a hall the MAV has to cross.
name: crowd_of_five
duration_s: 30
world: {bounds_min: [-1.0, -5.0, 0.0], bounds_max: [13.0, 5.0, 3.0]}
mav: {start: [0.0, 0.0, 1.2], goal: [12.0, 0.0, 1.2], max_speed_mps: 1.5}
walkers:
  - waypoints: [[3.0, -4.0, 0.9], [3.0, 4.0, 0.9]]
    speed_mps: 1.2
  - waypoints: [[6.0, 4.0, 0.9], [6.0, -4.0, 0.9]]
    speed_mps: 1.0
    start_delay_s: 1.0
  - waypoints: [[9.0, -4.0, 0.9], [9.0, 4.0, 0.9]]
    speed_mps: 1.3
    start_delay_s: 2.0
  - waypoints: [[11.0, 3.0, 0.9], [4.0, -3.0, 0.9]]
    speed_mps: 1.1
  - waypoints: [[12.0, -2.0, 0.9], [2.0, 1.0, 0.9]]
    speed_mps: 0.8
    loop: false
    start_delay_s: 3.0
