camera { position 0 0 -5 size 320.5 240 }
