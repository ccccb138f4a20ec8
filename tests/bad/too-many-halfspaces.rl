object s { sphere center 0 0 0 radius 1
  halfspace 0 0 1 1
  halfspace 0 0 1 1
  halfspace 0 0 1 1
  halfspace 0 0 1 1
  halfspace 0 0 1 1
  halfspace 0 0 1 1
  halfspace 0 0 1 1
  halfspace 0 0 1 1
  halfspace 0 0 1 1
  halfspace 0 0 1 1
  halfspace 0 0 1 1
  halfspace 0 0 1 1
  halfspace 0 0 1 1
  halfspace 0 0 1 1
  halfspace 0 0 1 1
  halfspace 0 0 1 1
  halfspace 0 0 1 1
}
