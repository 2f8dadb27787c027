# wbc: the virtual-Cartesian-impedance whole-body controller and its QP solver (qp/).
surefoot_add_library(wbc SOURCES qp/dense_qp_solver.cc DEPS Eigen3::Eigen)
