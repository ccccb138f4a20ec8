object p { polygon vertex 1 1 1 vertex 1 1 1 vertex 1 1 1 vertex 1 1 1 }
