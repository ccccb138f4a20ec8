object p { plane point 0 0 0 vectors 1 2 3 2 4 6 }
