"""Figures of fowtfd's results, apart from the code that computes them.

The compute layers (:mod:`fowtfd.models`, :mod:`fowtfd.linearize`, :mod:`fowtfd.fd`, the studies)
return arrays and summaries; the modules here draw them (the split of python-control's
``timeresp`` / ``timeplot``).  Every figure is written by :func:`.save.save_figure` (headless Agg
backend, atomic write, the figure closed).  This layer sits beside :mod:`fowtfd.runs` (neither
imports the other) and below the studies and the CLI, which call it.

matplotlib is imported inside :func:`.save.pyplot`, the one place, when a figure is drawn: the
studies import these modules at their top, and a run without figures (``--no-plot``) should not
pay matplotlib's ~0.3 s import.
"""
