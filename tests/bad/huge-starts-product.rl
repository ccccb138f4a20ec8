solver { starts 5000 5000 }
