"""Inputs at the contact: wheel flats and profiles, rail defects and roughness, and the input table the loops read."""
