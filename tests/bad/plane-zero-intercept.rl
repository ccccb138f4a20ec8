object p { plane intercepts 1 0 3 }
