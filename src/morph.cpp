// morph.cpp: (in progress)
