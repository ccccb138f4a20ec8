object s { implicit system("rm") + x
  box -1 -1 -1 1 1 1 }
