# estimation: contact forces from joint torques, contact detection, the momentum observer, the
# base state Kalman filter, the surface normal, and the per-cycle Estimator that runs them.
surefoot_add_library(estimation
  SOURCES contact_force_estimator.cc contact_detector.cc momentum_observer.cc
          base_state_estimator.cc surface_normal.cc estimator.cc
  DEPS surefoot::model surefoot::hal surefoot::config Eigen3::Eigen)
