object s { implicit x) } #declare X = 1; sphere { 0, 1
  box -1 -1 -1 1 1 1 }
