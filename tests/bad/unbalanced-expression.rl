object s { implicit (x^2 + y^2 + z^2 - 1
  box -1 -1 -1 1 1 1 }
