object m { polyhedron
  vertex 0 0 0
  vertex 1 0 0
  vertex 0 1 0
  face 1 2 4
}
