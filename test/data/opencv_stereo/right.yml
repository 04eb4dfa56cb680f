%YAML:1.0
---
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 5.4234010500293823e+02, 0., 3.2832574632717314e+02, 0.,
       5.4160123200524140e+02, 2.4695310235140022e+02, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -2.8059272452568290e-01, 1.0444291834439901e-01,
       -5.5868199170296996e-04, 1.2990738316354337e-03,
       -2.3838035301857224e-02 ]
