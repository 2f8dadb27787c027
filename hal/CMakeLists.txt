# hal: the Hardware interface and lifecycle; knows no simulator and no middleware.
surefoot_add_library(hal SOURCES hardware.cc)
add_subdirectory(can)
