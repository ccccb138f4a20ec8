object s {
  sphere center 0 0