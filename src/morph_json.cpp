// morph_json.cpp: (in progress)
