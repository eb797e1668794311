# Runtime budgets checked by dodge-budget (2 cores: thread A detect + track at the camera rate,
# thread B the MPC every 60 ms, each pinned to its own core). Milliseconds. These are the
# defaults for the development host (AMD EPYC, 2 cores); a Jetson gets its own file.
detect_track_p99_ms: 2.0
mpc_p99_ms: 5.0
end_to_end_p99_ms: 80.0         # frame arrival -> first command computed with it (<= 60 ms + work)
max_detect_deadline_misses: 0   # detect + track longer than the 16.7 ms frame period
max_mpc_deadline_misses: 0      # an MPC step longer than its 60 ms period
