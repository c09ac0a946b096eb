// morph_glb.cpp: (in progress)
