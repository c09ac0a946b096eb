// mesh_adjacency.cpp (in progress)
