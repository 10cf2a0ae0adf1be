"""What the compiled kernel's ``step`` returns and where it leaves the frontier: shared by the
kernel (``fast``) and its loader (``kernel``), which imports no numba."""

FOUND, PAUSED, ENDED, CHUNK = 0, 1, 2, 3
FRONTIER = 15  # the slot of the state's counters (``scal``, see fast) holding the frontier f
