object c { cone apex 0 0 0 axis 0 1 0 angle 90 }
