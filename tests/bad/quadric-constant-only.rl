object q { quadric coeffs 0 0 0 0 0 0 0 0 0 1 }
