image_width: 768
image_height: 576
camera_name: camera
camera_matrix:
  rows: 3
  cols: 3
  data: [1006.4755493134669, 0, 388.31199132822002, 0, 1001.3731302733842, 279.52680726659435, 0, 0, 1]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.13668378500707204, -0.032126335677894413, 0, 0, 0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
projection_matrix:
  rows: 3
  cols: 4
  data: [1006.4755493134669, 0, 388.31199132822002, 0, 0, 1001.3731302733842, 279.52680726659435, 0, 0, 0, 1, 0]
