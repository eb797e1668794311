# dodge replay layout: camera of depth/NNNNNN.png (see harness/README.md)
width: 212
height: 120
fx: 107.5
fy: 107.5
cx: 105.5
cy: 59.5
depth_scale: 0.001
rate_hz: 60
camera_to_body:
  rpy_deg: [0, -0, 0]
  translation_m: [0, 0, 0]
