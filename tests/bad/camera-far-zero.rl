camera { far 0 0 0 }
