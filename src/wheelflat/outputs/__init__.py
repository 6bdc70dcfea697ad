"""Outputs: the result object, what the track and the instruments read from a run, and the plots."""
