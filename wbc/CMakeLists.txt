# wbc: the virtual-Cartesian-impedance whole-body controller and its QP solver (qp/).
surefoot_add_library(wbc SOURCES qp/dense_qp_solver.cc DEPS Eigen3::Eigen)

# ---- WBC, balance modes, the lock-step controller (branch wbc) ----
target_sources(surefoot_wbc PRIVATE
  whole_body_controller.cc balance_modes.cc support_polygon.cc wbc_rt_controller.cc)
target_link_libraries(surefoot_wbc PUBLIC surefoot::estimation surefoot::model surefoot::config surefoot::hal)
# The lock-step runner's controller (sim/controller.h) is its own library, so that surefoot::wbc
# does not depend on the simulator (sim/ is configured after wbc/; CMake resolves it at generate).
surefoot_add_library(wbc_controller SOURCES wbc_controller.cc
  DEPS surefoot::wbc surefoot::sim surefoot::daemon)
# ---- end wbc ----

# ---- the MPC's policy as the WBC's reference (branch walk) ----
target_sources(surefoot_wbc PRIVATE policy_reference.cc)
target_link_libraries(surefoot_wbc PUBLIC surefoot::mpc_walk)
# ---- end walk ----
