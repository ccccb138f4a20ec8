const pi = 3
