"""Plotting (matplotlib, Agg backend).  Imported lazily: nothing here is loaded by ``motorsel --help``.

Compute and present are separate: the data come from :mod:`motorsel.paper` (and the engine); the modules
here only draw them.
"""
