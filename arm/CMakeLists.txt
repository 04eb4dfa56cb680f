homing_library(NAME arm
  SOURCES src/mast_pointing.cpp src/serial_chain.cpp src/velocity_control.cpp src/viper850.cpp
  DEPS homing::core
  PRIVATE_DEPS fmt::fmt)
