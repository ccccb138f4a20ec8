light sun { far 0 0 0 }
