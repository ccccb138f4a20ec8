camera { position 0 0 -5 size 0 240 }
