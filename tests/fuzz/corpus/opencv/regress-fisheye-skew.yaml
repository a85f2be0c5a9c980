%YAML:1.0
---
image_width: 768
image_height: 576
fisheye_model: 1
camera_matrix: !!opencv-matrix
  rows: 3
  cols: 3
  dt: d
  data: [1006.748253788726137, 1, 388.39668545748532, 0, 1001.646459824967, 279.5059214493661, 0, 0, 1]
distortion_coefficients: !!opencv-matrix
  rows: 4
  cols: 1
  dt: d
  data: [0.14137787453356804, 1.7815939739017757, -22.944487847155841, 95.528487539756952]
avg_reprojection_error: 0.28785993872820287
