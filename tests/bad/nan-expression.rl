const a = sqrt(-1)
