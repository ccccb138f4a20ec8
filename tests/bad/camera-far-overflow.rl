camera { far 1.5e308 0 1.5e308 }
