light sun { far 1.5e308 1.5e308 0 }
