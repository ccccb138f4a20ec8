solver { method magic }
