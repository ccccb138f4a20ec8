camera { position 0 0 -5 size 100000 100000 }
