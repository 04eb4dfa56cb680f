# A recorded sequence: ViSP's mbt/cube (Debian visp-images-data, 218 frames of a cube
# moved by hand), tracked from ViSP's own start pose with its .cao model. No ground truth
# is recorded with it; the oracle test compares with ViSP's EDGE+KLT tracker instead.
kind: sequence
name: mbt_cube
images: /usr/share/visp-images-data/ViSP-images/mbt/cube/image%04d.pgm
camera: mbt_cube_camera.xml
models:
  - cao: /usr/share/visp-images-data/ViSP-images/mbt/cube.cao
    sample_step_px: 4      # cube.xml's vpMe step and range
    search_range_px: 7
    max_iterations: 30
initial_pose: /usr/share/visp-images-data/ViSP-images/mbt/cube.0.pos
rate_hz: 30
