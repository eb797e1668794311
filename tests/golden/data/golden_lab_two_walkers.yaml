# The golden recording's scenario (README.md here): lab_two_walkers (the paper's Scenario 1)
# cut to its first 4 s — the first walker crosses the flight path at 2.5 s, the second one
# appears — rendered at a quarter of the D435's resolution (212 x 120, intrinsics scaled) and
# without depth noise, so that the committed PNGs compress to about 10 kB a frame. World,
# walkers and gusts are lab_two_walkers.yaml's.
name: golden_lab_two_walkers
duration_s: 4
world: {bounds_min: [-1.0, -4.0, 0.0], bounds_max: [9.0, 4.0, 3.0]}
mav: {start: [0.0, 0.0, 1.2], start_yaw_deg: 0, goal: [8.0, 0.0, 1.2], max_speed_mps: 1.5}
walkers:
  - waypoints: [[3.0, -3.0, 0.9], [3.0, 3.0, 0.9]]
    speed_mps: 1.2
    loop: true
  - waypoints: [[5.5, 3.0, 0.9], [5.5, -3.0, 0.9]]
    speed_mps: 1.2
    loop: true
    start_delay_s: 1.5
sensor: {width: 212, height: 120, fx: 107.5, fy: 107.5, cx: 105.5, cy: 59.5, rate_hz: 60, noise: false}
disturbance: {accel_sigma_mps2: [0.3, 0.3, 0.1], correlation_time_s: 0.5}
