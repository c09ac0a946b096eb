// placeholder: being written (polygon triangulation)
