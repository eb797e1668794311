# The paper's Scenario 2: a long narrow corridor with static and moving obstacles; the MAV may
# fly up to 2.4 m/s.
name: corridor
duration_s: 35
world: {bounds_min: [0.0, -1.6, 0.0], bounds_max: [32.0, 1.6, 3.0]}
mav: {start: [1.0, 0.0, 1.2], start_yaw_deg: 0, goal: [30.0, 0.0, 1.2], max_speed_mps: 2.4}
static_obstacles:
  # A cabinet against the left wall and a pillar near the right one.
  - {type: box, center: [8.0, 1.15, 1.0], size: [1.2, 0.9, 2.0], yaw_deg: 0}
  - {type: cylinder, center: [16.0, -1.05, 1.5], radius: 0.25, height: 3.0}
  - {type: box, center: [24.0, -1.2, 0.6], size: [0.8, 0.8, 1.2], yaw_deg: 15}
walkers:
  # Someone walking down the corridor towards the MAV on its right-hand side.
  - waypoints: [[27.0, -0.6, 0.9], [3.0, -0.6, 0.9]]
    speed_mps: 1.0
    loop: false
  # Someone crossing the corridor between two doors.
  - waypoints: [[20.0, -1.2, 0.9], [20.0, 1.2, 0.9]]
    speed_mps: 1.2
    loop: true
    start_delay_s: 4.0
