// morph.cpp (in progress)
