material m"}#include"evil.inc { color 1 1 1 }
