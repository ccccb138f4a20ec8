object s { sphere center 0 0 0 radius 1
  scale 1 0 1 }
