object c { cylinder center 0 0 0 axis 0 0 0 radius 1 }
