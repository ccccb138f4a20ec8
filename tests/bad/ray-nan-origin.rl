ray r nan 0 0 1 0 0
