// map.cpp: placeholder.
#include "commands.h"
