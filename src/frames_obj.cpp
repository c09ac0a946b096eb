// frames_obj.cpp: (in progress)
