# terrain: the elevation map as the controller sees it and the Visual Foothold Adaptation (VFA):
# foothold height maps, safe cells, the safe convex region as foot-placement half-spaces.
# Includes model/ only (besides the standard library and Eigen).
surefoot_add_library(terrain
  SOURCES elevation_map.cc vfa.cc
  DEPS surefoot::model Eigen3::Eigen)
