camera { position 1 2 3 look_at 1 2 3 }
