const a = 2 * b
