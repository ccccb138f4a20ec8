object big { sphere center 0 0 0 radius 1e200 }
