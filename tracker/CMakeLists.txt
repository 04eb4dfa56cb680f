# edge/ (issue 4) and target/ (rover issues) land here.
homing_library(NAME tracker DEPS homing::models)
