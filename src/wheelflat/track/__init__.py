"""The track: the rail on its foundation in the moving frame, its Green's functions, kernels and their fits,
responses at a distance and at fixed points."""
