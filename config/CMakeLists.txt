# Configuration: the validating YAML reader every boundary file goes through, and the loaders of
# config/robot.yaml and config/controller.yaml.
surefoot_add_library(config
  SOURCES yaml_reader.cc config_loader.cc
  DEPS yaml-cpp)
