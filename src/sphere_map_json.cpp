// sphere_map_json.cpp: placeholder.
#include "spheremorph/report_json.h"
