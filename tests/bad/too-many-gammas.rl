object wall { plane point 0 0 -1 normal 0 0 1 }
object dot { points vertex 0 0 0 }
light l { point 0 0 5 }
camera { position 0 0 -5 }
effect e { kind shadow object dot on wall light l gamma 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 }
