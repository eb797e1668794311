# A person waits hidden behind a pillar and steps out across the MAV's path when it is close.
name: popout
duration_s: 20
world: {bounds_min: [-1.0, -4.0, 0.0], bounds_max: [11.0, 4.0, 3.0]}
mav: {start: [0.0, 0.0, 1.2], goal: [10.0, 0.0, 1.2], max_speed_mps: 1.5}
static_obstacles:
  - {type: cylinder, center: [4.0, 1.0, 1.5], radius: 0.4, height: 3.0}
walkers:
  # Directly behind the pillar as the MAV sees it from the start.
  - waypoints: [[5.0, 1.25, 0.9], [5.0, -3.5, 0.9]]
    speed_mps: 1.2
    loop: false
    start_delay_s: 2.5
