# The rover kinds (rover, rover_slopes, rover_drive, rover_images, vo_images,
# point_approach, nn_tracker), one folder each, and what they share in src/.
homing_kinds_library(NAME rover_kinds
  DEPS homing::scenario_config homing::loop homing::fixtures homing::servo homing::arm
       nlohmann_json::nlohmann_json fmt::fmt opencv_imgcodecs opencv_tracking
  PRIVATE_DEPS TBB::tbb)
