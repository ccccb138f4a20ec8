object p { plane point 0 0 0 vectors 1e200 0 0 0 1e200 0 }
