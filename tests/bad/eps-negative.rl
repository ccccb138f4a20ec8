solver { eps -1e-9 }
