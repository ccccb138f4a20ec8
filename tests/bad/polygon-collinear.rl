object p { polygon
  vertex 0 0 0
  vertex 1 1 1
  vertex 2 2 2
}
