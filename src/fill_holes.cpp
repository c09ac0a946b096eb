// placeholder: being written (hole filling)
