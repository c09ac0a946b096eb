// interpolate.cpp: (in progress)
