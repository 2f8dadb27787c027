# estimation: contact forces from joint torques and contact detection (more estimators to come).
surefoot_add_library(estimation
  SOURCES contact_estimator.cc
  DEPS surefoot::model surefoot::config)
