"""The built-in sweep files: the paper's Figs 3-4 (``Sweep.load("fig3a")``)."""
