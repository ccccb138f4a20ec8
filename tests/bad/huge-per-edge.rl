object wall { plane point 0 0 -1 normal 0 0 1 }
object dot { points vertex 0 0 0 }
light l { point 0 0 5 }
camera { position 0 0 -5 }
effect e { kind shadow object dot on wall light l per_edge 2000000000 }
