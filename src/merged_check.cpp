// merged_check.cpp: (in progress)
