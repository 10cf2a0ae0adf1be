"""Cable dynamics for `separate --simulate` (thesis 6.5.2): a serial chain with drag, free disks
on a fluid, frictionless contacts as an LCP (Lemke), PD-controlled robots, and the homotopy
tracking and word updates that trigger re-planning."""
