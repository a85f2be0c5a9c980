%YAML:1.0
---
image_width: 768
image_height: 576
camera_matrix: !!opencv-matrix
  rows: 3
  cols: 3
  dt: d
  data: [1006.4755493134669, 0, 388.31199132822002, 0, 1001.3731302733842, 279.52680726659435, 0, 0, 1]
distortion_coefficients: !!opencv-matrix
  rows: 1
  cols: 5
  dt: d
  data: [-0.13668378500707204, -0.032126335677894413, 0, 0, 0]
avg_reprojection_error: 0.28806834931889769
