"""Figures of a shearlab sweep (shearlab figures DIR): tools/figures/shearlab_figures.py is the
entry point; fitting.py holds the fits, sweep_table.py reads DIR/sweep.csv, sweep_figures.py
draws. Needs Debian's python3-matplotlib, python3-numpy and python3-pandas."""
