"""Figures (matplotlib, Agg): mode shapes, FRFs, MAC, Figs. 7–8 and 10, run-up, the crank."""
