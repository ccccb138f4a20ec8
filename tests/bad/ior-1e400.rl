material glass { ior 1e400 }
