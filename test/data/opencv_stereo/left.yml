%YAML:1.0
---
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 5.3606448604562706e+02, 0., 3.4236862794833741e+02, 0.,
       5.3600715964370829e+02, 2.3553174584630841e+02, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -2.6511846914975118e-01, -4.6595192251214203e-02,
       1.8317509615263375e-03, -3.1504525651583528e-04,
       2.5214293404885846e-01 ]
