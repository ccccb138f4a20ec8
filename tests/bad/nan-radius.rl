object s { sphere center 0 0 0 radius nan }
