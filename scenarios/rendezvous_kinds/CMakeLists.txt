# The rendezvous kinds (open_loop, closed_loop, sequence, translation_sweep), one folder each.
homing_kinds_library(NAME rendezvous_kinds
  DEPS homing::scenario_config homing::loop homing::fixtures homing::servo homing::arm
       nlohmann_json::nlohmann_json fmt::fmt opencv_imgcodecs
  PRIVATE_DEPS TBB::tbb)
