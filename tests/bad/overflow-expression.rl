const a = 1e200*1e200
