solver { starts 100000 100000 }
