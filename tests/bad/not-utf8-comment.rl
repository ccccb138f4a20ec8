# café in Latin-1
object s { sphere center 0 0 0 radius 1 }
