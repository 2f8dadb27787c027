# mpc/walk: the crawl's rolling plan and the real-time SQP (CrawlWalker), the MPC thread's part.
surefoot_add_library(mpc_walk
  SOURCES crawl_walker.cc
  DEPS surefoot::mpc_sqp surefoot::mpc_ocp)
