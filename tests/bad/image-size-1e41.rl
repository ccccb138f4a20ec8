camera { position 0 0 -5 size 1e41 240 }
