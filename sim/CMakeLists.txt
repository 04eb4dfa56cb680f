# The Embree renderer, sensor model and rover world land with issue 3 and later.
homing_library(NAME sim DEPS homing::models)
