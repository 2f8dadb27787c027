# wbc: the virtual-Cartesian-impedance whole-body controller and its QP solver (qp/).
surefoot_add_library(wbc SOURCES qp/dense_qp_solver.cc DEPS Eigen3::Eigen)

# ---- WBC, balance modes (branch wbc) ----
# The lock-step runner's WBC controller is a simulator adapter: sim/wbc_controller.h.
target_sources(surefoot_wbc PRIVATE
  whole_body_controller.cc balance_modes.cc wbc_rt_controller.cc)
target_link_libraries(surefoot_wbc PUBLIC surefoot::estimation surefoot::model surefoot::config surefoot::hal)
# ---- end wbc ----

# ---- the MPC's policy as the WBC's reference (branch walk) ----
target_sources(surefoot_wbc PRIVATE policy_reference.cc)
target_link_libraries(surefoot_wbc PUBLIC surefoot::mpc_walk)
# ---- end walk ----
