# estimation: contact forces from joint torques and contact detection (more estimators to come).
surefoot_add_library(estimation
  SOURCES contact_estimator.cc
  DEPS surefoot::model surefoot::config)

# ---- momentum observer, base state filter, surface normal, the per-cycle Estimator (branch wbc) ----
target_sources(surefoot_estimation PRIVATE
  contact_jacobians.cc momentum_observer.cc base_state_estimator.cc surface_normal.cc gyro_bias.cc estimator.cc)
target_link_libraries(surefoot_estimation PUBLIC surefoot::hal Eigen3::Eigen)
# ---- end wbc ----
