"""The data layer: s-expression logic, object catalog, task specs, knowledge bases and suites.

Pure Python (no gymnasium, no torch), so validation and listing stay fast.
"""
