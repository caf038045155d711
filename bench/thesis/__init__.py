"""Pieces of bench/thesis_cases.py: the variants, the runner, the readers and the reports."""
