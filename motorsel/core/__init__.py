"""Pure physics core: numpy/scipy only, SI floats or arrays in and out, no I/O.

This package must not import pandas, SQLAlchemy, typer, rich, pint or matplotlib (a test enforces it).
"""
