# a scene with nothing in it

   # still nothing
