solver { dt 0 }
