"""Small tools every room uses: numba's njit and its cache, atomic file writes, signals, the worker watch, the
version."""
