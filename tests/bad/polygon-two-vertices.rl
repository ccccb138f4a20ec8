object p { polygon vertex 0 0 0 vertex 1 0 0 }
