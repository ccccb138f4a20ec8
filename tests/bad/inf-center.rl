object s { sphere center 0 -inf 0 radius 1 }
