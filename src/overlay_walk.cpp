// overlay_walk.cpp (in progress)
