object s { sphere center 0 0 0 radius 1 }
ray r 0 0 -3 0 0 1
expect r.t[1001] = 2 tol 1e-9
