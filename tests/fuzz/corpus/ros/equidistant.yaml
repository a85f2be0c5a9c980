image_width: 768
image_height: 576
camera_name: camera
camera_matrix:
  rows: 3
  cols: 3
  data: [1006.7482537826137, 0, 388.39668545748532, 0, 1001.646459824967, 279.5059214493661, 0, 0, 1]
distortion_model: equidistant
distortion_coefficients:
  rows: 1
  cols: 4
  data: [0.14137787453356804, 1.7815939739017757, -22.944487847155841, 95.528487539756952]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
projection_matrix:
  rows: 3
  cols: 4
  data: [1006.7482537826137, 0, 388.39668545748532, 0, 0, 1001.646459824967, 279.5059214493661, 0, 0, 0, 1, 0]
